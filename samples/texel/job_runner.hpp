#pragma once
// The jobs of texel render, batch and bench over one engine session (session/session.hpp):
// each job's scene and view handed to it, then the render, its checks and the output file.

#include <optional>
#include <string>

#include "session/session.hpp"
#include "texel/job_plan.hpp"

namespace texel::cli::job {

// Jobs over one session. Its device is made when the first job needs it (after its scene
// loaded, so a missing file fails before any device work).
class JobRunner {
public:
    explicit JobRunner(session::DeviceOptions device) : m_session(std::move(device)) {}

    // Renders one job and writes its output atomically. On a failure once rendering has
    // begun, an earlier .png/.exr at the output is removed so no stale result remains.
    std::optional<Failure> run(const Job& job, JobTimes* times, bool print_stats);

    session::Session& session() { return m_session; }
    const session::Session& session() const { return m_session; }

private:
    std::optional<Failure> render_and_write(const Job& job, JobTimes* times, bool print_stats,
                                            bool* rendering);
    // The rendered image written to -o (PNG or EXR) and its statistics printed.
    std::optional<Failure> write_output(const Job& job, render::RenderResult& result,
                                        JobTimes* times, bool print_stats);

    session::Session m_session;
};

}  // namespace texel::cli::job
