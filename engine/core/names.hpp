#pragma once
// Name <-> value tables for enumerations that users name (an option's values, a job key's,
// a report's labels): written once, beside the enumeration, and read by every parser and
// printer, so the CLI, the job list, --help, the reports and the samples cannot disagree.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace texel {

template <class E>
struct Named {
    std::string_view name;
    E value;
    // An alias is accepted when parsing but never printed or listed.
    bool alias = false;
};

// The value a name stands for (aliases included); none for an unknown name.
template <class E, std::size_t N>
constexpr std::optional<E> from_name(const Named<E> (&table)[N], std::string_view name) {
    for (const Named<E>& n : table) {
        if (n.name == name) {
            return n.value;
        }
    }
    return std::nullopt;
}

// The printed name of a value: its first entry that is not an alias ("?" if none).
template <class E, std::size_t N>
constexpr std::string_view name_of(const Named<E> (&table)[N], E value) {
    for (const Named<E>& n : table) {
        if (n.value == value && !n.alias) {
            return n.name;
        }
    }
    return "?";
}

// Every printed name, in table order (for CLI11's IsMember, help and messages).
template <class E, std::size_t N>
std::vector<std::string> names_of(const Named<E> (&table)[N]) {
    std::vector<std::string> out;
    for (const Named<E>& n : table) {
        if (!n.alias) {
            out.emplace_back(n.name);
        }
    }
    return out;
}

// Every value, in table order, once (aliases skipped): what a sweep over the enumeration
// runs.
template <class E, std::size_t N>
std::vector<E> values_of(const Named<E> (&table)[N]) {
    std::vector<E> out;
    for (const Named<E>& n : table) {
        if (!n.alias) {
            out.push_back(n.value);
        }
    }
    return out;
}

// "a, b or c": the printed names for a message.
template <class E, std::size_t N>
std::string names_list(const Named<E> (&table)[N], std::string_view last_join = " or ") {
    const std::vector<std::string> names = names_of(table);
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) {
            out += i + 1 == names.size() ? std::string(last_join) : std::string(", ");
        }
        out += names[i];
    }
    return out;
}

}  // namespace texel
