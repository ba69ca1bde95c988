#pragma once
/// Every bound on what a user can ask for, in one place (docs/robustness.md lists them with
/// the message a user gets): input files are read up to a size, and every count is checked
/// before the work starts.

#include <cstddef>
#include <cstdint>

namespace bridgepound::limits {

/// Input files, bytes: a bridge or study file, a record, an OpenSees export's calibration.json.
inline constexpr std::uintmax_t kBridgeFileBytes = std::uintmax_t{4} << 20;
inline constexpr std::uintmax_t kStudyFileBytes = std::uintmax_t{4} << 20;
inline constexpr std::uintmax_t kRecordFileBytes = std::uintmax_t{512} << 20;
inline constexpr std::uintmax_t kCalibrationFileBytes = std::uintmax_t{16} << 20;
/// A sweep's results.csv read back (`fragility RESULTS.csv`).
inline constexpr std::uintmax_t kResultsFileBytes = std::uintmax_t{1} << 30;
/// A sweep's journal (bridgepound's own file, re-read by --resume).
inline constexpr std::uintmax_t kJournalBytes = std::uintmax_t{8} << 30;

/// Samples of one record, its padding included (motion.pad).
inline constexpr double kRecordPoints = 1e8;
/// Steps of one analysis at its dt.
inline constexpr double kSteps = 1e9;
/// Rows of one analysis's history (with history: history.csv, or kept in memory).
inline constexpr double kHistoryRows = 2e7;
/// Calibration: points of the bracketing scan, restitutions of one `calibrate --restitution`.
inline constexpr int kScanPoints = 10000;
inline constexpr int kRestitutions = 1000;
/// Records of one suite (a study's motions, `motion --spectrum`'s sources), and the bytes
/// of a suite file.
inline constexpr std::size_t kSuiteRecords = 1000;
inline constexpr std::uintmax_t kSuiteFileBytes = std::uintmax_t{1} << 20;
/// Threads of one process (--jobs).
inline constexpr int kJobs = 1024;
/// Cases of one study (each case's bridge is built before any runs).
inline constexpr std::size_t kCases = 1000000;
/// The last component of an --out folder's name, characters (its staging folder beside it
/// adds 18 and must fit the file system's 255).
inline constexpr std::size_t kOutNameChars = 200;

/// The largest values a bridge file's keys take (beyond them a value is surely a typing
/// error, and products such as sqrt(k m) or k g could overflow): SI.
inline constexpr double kMass_kg = 1e12;
inline constexpr double kStiffness_N_per_m = 1e16;
inline constexpr double kDamping_N_s_per_m = 1e16;
inline constexpr double kHertzStiffness_N_per_m1_5 = 1e20;
inline constexpr double kForce_N = 1e16;
inline constexpr double kGap_m = 100.0;
inline constexpr double kDampingRatio = 1e4;
inline constexpr double kInitialDisplacement_m = 100.0;
inline constexpr double kInitialVelocity_m_s = 1000.0;
inline constexpr double kScale = 1e4;
inline constexpr double kDuration_s = 1e7;
/// A record's sample interval (motion.dt, an AT2 file's DT, a two-column file's times, a
/// built-in's dt), s.
inline constexpr double kRecordDtMin_s = 1e-6;
inline constexpr double kRecordDtMax_s = 10.0;

}  // namespace bridgepound::limits
