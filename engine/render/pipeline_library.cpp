#include "render/pipeline_library.hpp"

#include "core/hash.hpp"

namespace texel::render {

std::uint64_t program_id(const std::vector<ShaderStageSource>& stages) {
    Hasher h;
    for (const ShaderStageSource& s : stages) {
        h.string(s.file);
        for (const auto& [name, value] : s.defines) {
            h.string(name);
            h.string(value);
        }
        h.string("|");
    }
    return h.digest();
}

std::size_t PipelineLibrary::KeyHash::operator()(const PipelineKey& key) const {
    Hasher h;
    h.value(key);
    return static_cast<std::size_t>(h.digest());
}

Result<const PipelineEntry*> PipelineLibrary::get(
    const PipelineKey& key, const std::function<Result<PipelineEntry>()>& build) {
    if (auto it = m_entries.find(key); it != m_entries.end()) {
        return static_cast<const PipelineEntry*>(it->second.get());
    }
    auto entry = build();
    TEXEL_TRY(entry);
    ++m_built;
    auto owned = std::make_unique<PipelineEntry>(std::move(*entry));
    const PipelineEntry* p = owned.get();
    m_entries.emplace(key, std::move(owned));
    return p;
}

}  // namespace texel::render
