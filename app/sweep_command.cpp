#include "sweep_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/report/plot.hpp"
#include "bridgepound/report/statistics_figure.hpp"
#include "bridgepound/study/journal.hpp"
#include "bridgepound/study/statistics.hpp"
#include "bridgepound/study/study.hpp"
#include "mpi_sweep.hpp"
#include "signals.hpp"
#include "warnings.hpp"

namespace bridgepound::cli {

namespace bp = bridgepound;
namespace fs = std::filesystem;

namespace {

/// A progress bar on stderr (cases done, rate, time left), redrawn at most 10 times a second.
class ProgressBar {
 public:
  void operator()(std::size_t done, std::size_t total) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - start_).count();
    const double rate = s > 0 ? static_cast<double>(done) / s : 0.0;
    const double left = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
    const int width = 30, filled = static_cast<int>(width * done / std::max<std::size_t>(1, total));
    std::fprintf(stderr, "\r[%s%s] %zu/%zu cases, %.0f/s, %.0f s left ", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), done, total, rate, left);
    if (done == total) std::fprintf(stderr, "\n");
  }

 private:
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

/// What a sweep's journal is tied to: the contents of every input (the program, the study
/// file, its bridge file, [set] and every record as read). Every MPI rank must compute the
/// same (it must read the same inputs).
std::string sweep_fingerprint(const std::string& version, const std::string& study_file,
                              const bp::study::PreparedStudy& prepared) {
  std::string bytes = version + "\n" +
                      bp::core::read_input_file(study_file, bp::limits::kStudyFileBytes, "", "the study file") + "\n" +
                      prepared.bridge_text() + "\n";
  for (const auto& o : prepared.spec().set) bytes += o.first + "=" + o.second + "\n";
  bytes += prepared.records_digest();
  return bp::study::fingerprint(bytes);
}

int cmd_sweep(const std::string& version, const std::string& study_file, int jobs, const std::string& out, bool force,
              bool resume) {
  namespace mpi = bp::cli::mpi;
  if (jobs < 0 || jobs > bp::limits::kJobs)
    throw bp::InputError({"command line", 0, "--jobs", std::to_string(jobs),
                          fmt::format("expected 1 to {} jobs (0: every core)", bp::limits::kJobs)});
#ifdef BRIDGEPOUND_WITH_MPI
  // Under mpirun (or srun) the ranks share the sweep (app/mpi_sweep.hpp); started directly,
  // this is one process and MPI is never initialised.
  std::optional<mpi::Session> session;
  if (mpi::launched_by_mpi()) session.emplace();
  if (session && session->rank() > 0) {
    session->work([&] {
      auto prepared = std::make_unique<bp::study::PreparedStudy>(bp::study::load_study(study_file), std::max(0, jobs));
      auto fp = sweep_fingerprint(version, study_file, *prepared);
      return std::pair{std::move(prepared), std::move(fp)};
    }, std::max(0, jobs));
    return 0;  // rank 0 reports the sweep, and any error
  }
#else
  if (mpi::launched_with_others()) {
    if (mpi::launcher_rank() > 0) return 2;  // rank 0 says why
    throw bp::InputError({"command line", 0, "mpirun", "",
                          "this bridgepound was built without MPI, so each rank would run the whole sweep: build it "
                          "with MPI (cmake -DBRIDGEPOUND_MPI=ON, docs/cluster.md) or run it without mpirun"});
  }
#endif
  // Every input checked before anything is written: the study, every case's bridge, every
  // record, the --out folder; only then the journal.
  const auto study = bp::study::load_study(study_file);
  bp::study::PreparedStudy prepared(study, jobs);
  for (const auto& w : prepared.warnings()) bp::cli::print_warnings({w});
  std::vector<fs::path> inputs = {study_file, study.bridge_file};
  for (const auto& m : study.motions)
    if (m.rfind("builtin:", 0) != 0) inputs.push_back(m);
  const fs::path target = bp::io::OutputDir::check(
      out.empty() ? bp::io::default_output_dir(study_file, "sweep") : fs::path(out), force, inputs);
  // Each finished case goes to a journal beside the results folder, so a crash or a kill
  // loses nothing: --resume runs only the cases missing. The journal is the sweep's lock.
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const fs::path journal_path = parent / ("." + target.filename().string() + ".sweep-journal");
  const std::string fingerprint = sweep_fingerprint(version, study_file, prepared);
  bp::study::Journal journal(journal_path, fingerprint, resume);
  if (resume) {  // a killed run's half-written staging folder is of no use now (the lock is ours)
    const std::string stale = "." + target.filename().string() + ".partial-";
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(parent, ec))
      if (e.path().filename().string().rfind(stale, 0) == 0) fs::remove_all(e.path(), ec);
  }
  bp::io::OutputDir dir(target, force, inputs);
  bp::study::Options opt;
  opt.jobs = jobs;
  opt.done = &journal.done();
  opt.on_row = [&journal](std::size_t i, const std::string& row) { journal.append(i, row); };
  if (resume && !journal.done().empty())
    fmt::print("resuming {}: {} cases already finished{}\n", study_file, journal.done().size(),
               journal.rejected() ? fmt::format(", {} journal row(s) that failed their checksum run again",
                                                journal.rejected())
                                  : std::string());
  ProgressBar bar;
  if (isatty(STDERR_FILENO)) opt.progress = [&bar](std::size_t d, std::size_t t) { bar(d, t); };
  const auto t0 = std::chrono::steady_clock::now();
  bp::cli::note_sweep(study_file, target, journal_path);
#ifdef BRIDGEPOUND_WITH_MPI
  mpi::Stats stats;
  const std::string csv = session ? session->coordinate(prepared, opt, fingerprint, stats) : bp::study::run_study(prepared, opt);
#else
  const std::string csv = bp::study::run_study(prepared, opt);
#endif
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bp::io::write_text(dir.staging() / "results.csv", csv);
  // Over a suite: each point's spread across the records, and the peak's figure.
  std::string statistics_note;
  if (study.motions.size() > 1) {
    const auto st = bp::study::statistics(csv);
    bp::io::write_text(dir.staging() / "statistics.csv", st.csv());
    statistics_note = fmt::format("\n  across its {} records: median, log-std, 16 and 84 % per point in {}/statistics.csv",
                                  study.motions.size(), dir.target().string());
    if (const auto f = bp::report::statistics_figure(
            st, "peak_abs_displacement_m", "statistics",
            fmt::format("Peak deck displacement over {} records: median and 16-84 % band", study.motions.size()))) {
      if (bp::report::gnuplot_available()) {
        bp::report::plot(*f, dir.staging());
        statistics_note += " and statistics.png";
      } else {
        bp::report::write_plot_files(*f, dir.staging());
        statistics_note += " (gnuplot was not found: statistics.gp and .dat, no PNG)";
      }
    }
  }
  dir.commit();
  journal.remove();
  const auto n = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;
  fmt::print("sweep {}: {} analyses in {:.2f} s\n  results in {}/results.csv{}\n", study_file, n, seconds,
             dir.target().string(), statistics_note);
#ifdef BRIDGEPOUND_WITH_MPI
  if (session)
    fmt::print("  {} MPI rank(s), {} thread(s) on rank 0; {} rows from the other ranks in {} chunks, gathered in "
               "{:.1f} us per row on rank 0\n",
               stats.ranks, stats.threads_rank0, stats.rows_from_workers, stats.chunks,
               stats.rows_from_workers ? 1e6 * stats.gather_s / static_cast<double>(stats.rows_from_workers) : 0.0);
#endif
  return 0;
}

}  // namespace

Subcommand add_sweep_command(CLI::App& app, const std::string& version) {
  struct Args {
    std::string file, out;
    int jobs = 0;
    bool force = false, resume = false;
  };
  auto a = std::make_shared<Args>();
  auto* sweep = app.add_subcommand("sweep", "Many analyses: the cartesian product of a study file's models, motions "
                                            "and varied bridge keys, in parallel; one results.csv. In the MPI build, "
                                            "`mpirun -np N bridgepound sweep STUDY.toml` shares the cases over N ranks "
                                            "and writes the same results.csv (docs/cluster.md)");
  sweep->add_option("STUDY", a->file, "Study file (TOML)")->required();
  sweep->add_option("--jobs,-j", a->jobs,
                    "Parallel jobs (default: every core; under mpirun: per rank, default the cores the rank is bound to)");
  sweep->add_option("--out", a->out, "Results folder (default: a new folder named after the study)");
  sweep->add_flag("--force", a->force, "Replace an existing results folder given with --out");
  sweep->add_flag("--resume", a->resume,
                  "Continue a sweep that was interrupted (crash, kill): run only the cases its journal lacks");
  return {sweep, [a, version] { return cmd_sweep(version, a->file, a->jobs, a->out, a->force, a->resume); }};
}

}  // namespace bridgepound::cli
