#pragma once
// The texel program run as a child process, for the CLI tests: each test gets its own
// folder under the build tree, every render runs with validation on, and a failing
// command is checked to leave every file - inputs and outputs - byte for byte as it was.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

namespace texel::test {
namespace fs = std::filesystem;

struct ProcessResult {
    int exit_code = -1;
    std::string out;
    std::string err;
};

// The whole text of a file ("" when missing).
std::string slurp(const std::filesystem::path& p);

// A project test scene written beside the test's folder (outside the checked one).
std::filesystem::path write_scene(const std::filesystem::path& m_dir, const std::string& name);

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "cli" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }

    // Arguments are passed through the shell in single quotes (none of ours contain one).
    // Every render runs with validation on. `env` is prepended as VAR=value assignments.
    ProcessResult texel(std::vector<std::string> args, const std::string& env = "") {
        if (!args.empty() && (args[0] == "render" || args[0] == "batch" || args[0] == "bench") &&
            std::find(args.begin(), args.end(), "--validate") == args.end()) {
            args.push_back("--validate");
        }
        return run(TEXEL_CLI_PATH, args, env);
    }

    ProcessResult run(const std::string& program, const std::vector<std::string>& args,
                      const std::string& env = "") {
        std::string cmd = env + " '" + program + "'";
        for (const auto& a : args) {
            cmd += " '" + a + "'";
        }
        cmd += " >'" + (m_dir / "stdout.txt").string() + "' 2>'" + (m_dir / "stderr.txt").string() +
               "'";
        const int status = std::system(cmd.c_str());
        ProcessResult r;
        r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        r.out = slurp(m_dir / "stdout.txt");
        r.err = slurp(m_dir / "stderr.txt");
        return r;
    }

    std::string out(const std::string& name) const { return (m_dir / name).string(); }

    // Only the captured stdout/stderr may be in the folder: no output, no temporaries.
    void expect_no_outputs() const {
        for (const auto& e : fs::directory_iterator(m_dir)) {
            const std::string n = e.path().filename().string();
            EXPECT_TRUE(n == "stdout.txt" || n == "stderr.txt") << "left behind: " << e.path();
        }
    }

    // The bytes of every file in the test's folder and of every argument that names an
    // existing file (the command's inputs), captured output excepted.
    std::map<fs::path, std::string> snapshot(const std::vector<std::string>& args) const {
        std::map<fs::path, std::string> files;
        for (const auto& e : fs::directory_iterator(m_dir)) {
            const std::string n = e.path().filename().string();
            if (e.is_regular_file() && n != "stdout.txt" && n != "stderr.txt") {
                files[e.path()] = slurp_binary(e.path());
            }
        }
        for (const std::string& a : args) {
            std::error_code ec;
            if (fs::is_regular_file(a, ec)) {
                files[fs::path(a)] = slurp_binary(a);
            }
        }
        return files;
    }

    static std::string slurp_binary(const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }

    // A failing command: the exit code, a message on stderr, no "wrote", and every file
    // that was there before - inputs and anything at the output path - byte for byte as
    // it was, with nothing added.
    ProcessResult expect_failure(const std::vector<std::string>& args, const std::string& message,
                                 int exit_code) {
        const auto before = snapshot(args);
        const ProcessResult r = texel(args);
        EXPECT_EQ(r.exit_code, exit_code) << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << "stderr was: " << r.err;
        EXPECT_TRUE(r.out.empty() || r.out.find("wrote") == std::string::npos) << r.out;
        const auto after = snapshot(args);
        EXPECT_EQ(before.size(), after.size()) << "files were added or removed";
        for (const auto& [path, bytes] : before) {
            auto it = after.find(path);
            EXPECT_TRUE(it != after.end() && it->second == bytes)
                << path << " was changed or deleted";
        }
        return r;
    }

    // A failing render with -o x.png in the test's folder.
    void expect_render_failure(const std::vector<std::string>& extra, const std::string& message,
                               int exit_code = 1) {
        std::vector<std::string> args = {"render", "-o", out("x.png"), "--validate"};
        args.insert(args.end(), extra.begin(), extra.end());
        expect_failure(args, message, exit_code);
    }

    fs::path m_dir;
};

}  // namespace texel::test
