#pragma once
/// Result files (interface.md, "Outputs of run") and the folder that holds them.
/// A folder of results appears whole or not at all: files are written into a temporary
/// sibling folder that is renamed into place by commit().

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "bridgepound/calibrate/calibrate.hpp"
#include "bridgepound/run/run.hpp"

namespace bridgepound::io {

/// A results folder being written. The destructor removes it unless commit() succeeded; it is
/// listed with core::add_staging meanwhile, so a process stopped by a signal removes it too.
/// Every results folder holds a marker file, kMarker, by which --force knows a folder of
/// results from any other.
class OutputDir {
 public:
  static constexpr const char* kMarker = ".bridgepound-results";
  /// `target` must be a usable name (not empty, not "." or "..", its last part at most
  /// limits::kOutNameChars long; a trailing '/' is dropped) that does not exist, or with
  /// `replace` a folder of results (its marker, or empty) that holds none of `inputs`.
  /// Throws InputError naming --out otherwise.
  static std::filesystem::path check(const std::filesystem::path& target, bool replace,
                                     const std::vector<std::filesystem::path>& inputs = {});
  /// check(), then the staging folder beside the target.
  OutputDir(std::filesystem::path target, bool replace,
            const std::vector<std::filesystem::path>& inputs = {});
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Where to write files now (the temporary folder).
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  /// Moves the finished folder into place.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool replace_;
  bool committed_ = false;
};

/// A new folder name for results of `input` in the current directory: "STEM-SUFFIX",
/// then "STEM-SUFFIX-2", ... whichever does not exist yet.
std::filesystem::path default_output_dir(const std::string& input, const std::string& suffix);

/// The bridge as read: every key's value in SI, its unit and where it came from (file and
/// line, the option, or the default), with the step `settings` used where given.
nlohmann::json bridge_json(const model::BridgeSpec& bridge, const integrate::SolverSettings* settings = nullptr);

/// summary.json as a JSON value.
nlohmann::json summary_json(const run::Analysis& a);

/// history.csv written row by row as an analysis makes them: memory independent of the
/// record's length. close() after the run (it reports a failed write).
class HistoryCsv : public integrate::HistorySink {
 public:
  HistoryCsv(const model::Model& model, const std::filesystem::path& file);
  ~HistoryCsv() override;
  HistoryCsv(const HistoryCsv&) = delete;
  HistoryCsv& operator=(const HistoryCsv&) = delete;
  void row(double t_s, const double* x_m, const double* v_m_s, double deck_energy_J,
           const integrate::Energy& energy) override;
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// events.csv written as the run makes its events (EventSink), the same bytes as from
/// RunResult::events.
class EventsCsv : public integrate::EventSink {
 public:
  EventsCsv(const model::Model& model, const std::filesystem::path& file);
  ~EventsCsv() override;
  EventsCsv(const EventsCsv&) = delete;
  EventsCsv& operator=(const EventsCsv&) = delete;
  void events(const integrate::Event* events, std::size_t count) override;
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes summary.json, history.csv (if recorded and not streamed) and events.csv (if not
/// streamed) into `dir`.
void write_run_outputs(const run::Analysis& a, const std::filesystem::path& dir);

/// calibration.json as a JSON value (interface.md, Outputs of calibrate).
nlohmann::json calibration_json(const calibrate::Result& c, const calibrate::Settings& s);

/// Writes calibration.json and the two runs' outputs in model2/ and model3/ under `dir`.
void write_calibration_outputs(const calibrate::Result& c, const calibrate::Settings& s,
                               const std::filesystem::path& dir);

/// Writes text to a file (whole), throwing std::runtime_error on failure.
void write_text(const std::filesystem::path& file, const std::string& text);

}  // namespace bridgepound::io
