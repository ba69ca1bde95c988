// The OpenSees export (docs/opensees.md).
//
// - Golden files: the script of each model, in Tcl and in Python, equals tests/golden/ byte for
//   byte. Regenerate them only on purpose: BRIDGEPOUND_REGENERATE_GOLDEN=1 rewrites them.
// - Signs and argument orders, as read in the OpenSees source: the gap materials' gaps and
//   yield forces are negative (compression-only), the elements run from each abutment's left
//   end to its right end, the soil's E and Eneg are the right branches, etc.
// - An emulation: the Tcl script is read back and run by a small re-implementation of the
//   OpenSees commands it uses (zeroLength, Elastic, Viscous, ElasticPPGap, ViscoelasticGap,
//   Path, UniformExcitation, WilsonTheta and Newmark with Newton), written from the OpenSees
//   source. Its deck history is compared with bridgepound's: a wrong sign or argument order
//   shows as a different response. It is not OpenSees; the real check runs the scripts there.
// - The scripts' own language: with tclsh / python3 present, each script runs against stub
//   OpenSees commands (syntax, the analysis loop, the halving of a failed step).
// - The command line, once `export` is wired into app/main.cpp (skipped before).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bridgepound/contact/analysis.hpp"
#include "bridgepound/contact/contact.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/export/opensees.hpp"
#include "bridgepound/motion/ground_motion.hpp"
#include "bridgepound/run/run.hpp"
#include "support.hpp"

namespace {

namespace bp = bridgepound;
namespace os = bridgepound::opensees;
namespace fs = std::filesystem;
using bp::model::ModelKind;

const std::string kGoldenDir = std::string(BRIDGEPOUND_SOURCE_DIR) + "/tests/golden";
const char* kGoldenSine = "sine?amplitude=2&frequency=2&duration=0.2&dt=0.01";

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// The example bridge; model 1's golden script also starts the deck moving (initial state).
bp::model::BridgeSpec golden_bridge(ModelKind kind) {
  auto b = bptest::example_bridge();
  b.title = "The example bridge (golden test)";
  b.analysis.integrator = bp::model::IntegratorKind::kWilsonTheta;  // the source study's method
  b.analysis.dt_s = 0.005;
  if (kind == ModelKind::kGapSpring) b.initial_deck_velocity_m_s = 0.3;
  return b;
}

os::Calibration golden_calibration() {
  os::Calibration c;
  c.file = "calibration.json";
  c.equivalent_damping_N_s_per_m = 2.0e6;
  c.damper = bp::model::DamperVariant::kPlain;
  return c;
}

os::Options golden_options(ModelKind kind, os::Language language) {
  os::Options o;
  o.language = language;
  o.generator = "bridgepound (golden test)";
  if (kind == ModelKind::kEquivalentDamper) o.calibration = golden_calibration();
  return o;
}

std::string golden_script(ModelKind kind, os::Language language) {
  return os::script(golden_bridge(kind), kind, bp::motion::builtin_motion(kGoldenSine), golden_options(kind, language));
}

/// Compares `text` with tests/golden/NAME, or rewrites that file with
/// BRIDGEPOUND_REGENERATE_GOLDEN=1.
void expect_golden(const std::string& name, const std::string& text) {
  const fs::path file = fs::path(kGoldenDir) / name;
  const char* regen = std::getenv("BRIDGEPOUND_REGENERATE_GOLDEN");
  if (regen != nullptr && std::string(regen) == "1") {
    fs::create_directories(kGoldenDir);
    write_file(file, text);
    std::printf("[ GOLDEN   ] rewrote %s\n", file.string().c_str());
    return;
  }
  ASSERT_TRUE(fs::exists(file)) << file << " is missing: run the suite once with BRIDGEPOUND_REGENERATE_GOLDEN=1";
  const std::string golden = bptest::slurp(file);
  if (text == golden) return;
  std::istringstream a(text), b(golden);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga && !gb) break;
    if (!ga || !gb || la != lb) {
      ADD_FAILURE() << name << " differs from the golden file at line " << line << ":\n  now:    " << (ga ? la : "<end>")
                    << "\n  golden: " << (gb ? lb : "<end>")
                    << "\n(if the change is intended: BRIDGEPOUND_REGENERATE_GOLDEN=1, then review the diff)";
      return;
    }
  }
  ADD_FAILURE() << name << " differs from the golden file (line endings?)";
}

// ------------------------------------------------------------------ reading a Tcl script back

/// The script's commands, each a list of words; a braced word is one word without its braces,
/// comments (# lines, ;# tails) are gone.
std::vector<std::vector<std::string>> commands(const std::string& script) {
  std::vector<std::vector<std::string>> out;
  std::istringstream in(script);
  std::string line, cmd;
  int depth = 0;
  while (std::getline(in, line)) {
    if (depth == 0) {
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line[first] == '#') continue;
      const auto semi = line.find(";#");
      if (semi != std::string::npos) line.resize(semi);
    }
    for (char ch : line) depth += ch == '{' ? 1 : ch == '}' ? -1 : 0;
    cmd += line + "\n";
    if (depth > 0) continue;
    std::vector<std::string> words;
    std::string w;
    int d = 0;
    for (char ch : cmd) {
      if (ch == '{' && d++ == 0) continue;
      if (ch == '}' && --d == 0) {
        words.push_back(w);
        w.clear();
        continue;
      }
      if (d == 0 && std::isspace(static_cast<unsigned char>(ch))) {
        if (!w.empty()) words.push_back(w), w.clear();
        continue;
      }
      w += ch;
    }
    if (!w.empty()) words.push_back(w);
    if (!words.empty()) out.push_back(words);
    cmd.clear();
  }
  return out;
}

std::vector<std::vector<std::string>> find(const std::string& script, const std::string& name,
                                           const std::string& second = "") {
  std::vector<std::vector<std::string>> r;
  for (auto& c : commands(script))
    if (c[0] == name && (second.empty() || (c.size() > 1 && c[1] == second))) r.push_back(c);
  return r;
}

double number(const std::string& s) {
  std::size_t used = 0;
  const double v = std::stod(s, &used);
  EXPECT_EQ(used, s.size()) << "'" << s << "' is not a number";
  return v;
}

// ------------------------------------------------------------------ an OpenSees emulator

/// The OpenSees commands the exported Tcl scripts use, re-implemented from the OpenSees
/// source (file names in the comments) for one-dimensional models.
class Emulator {
 public:
  explicit Emulator(const std::string& script) {
    std::map<int, std::vector<std::string>> mats;
    std::vector<std::vector<std::string>> elements;
    for (const auto& c : commands(script)) {
      const std::string& n = c[0];
      if (n == "node") nodes_.push_back(std::stoi(c[1]));
      else if (n == "mass") mass_[std::stoi(c[1])] = number(c[2]);
      else if (n == "fix") fixed_.push_back(std::stoi(c[1]));
      else if (n == "uniaxialMaterial") mats[std::stoi(c[2])] = c;
      else if (n == "element") elements.push_back(c);
      else if (n == "timeSeries") read_series(c);
      else if (n == "pattern") {
        EXPECT_EQ(c, (std::vector<std::string>{"pattern", "UniformExcitation", "1", "1", "-accel", "1"}));
      } else if (n == "setNodeDisp" || n == "setNodeVel" || n == "setNodeAccel") {
        EXPECT_EQ(c.size(), 5u);
        EXPECT_EQ(c[2], "1");
        EXPECT_EQ(c[4], "-commit");
        auto& m = n == "setNodeDisp" ? x0_ : n == "setNodeVel" ? v0_ : a0_;
        m[std::stoi(c[1])] = number(c[3]);
      } else if (n == "integrator") {
        integrator_ = c[1];
        for (std::size_t i = 2; i < c.size(); ++i) integrator_args_.push_back(number(c[i]));
      } else if (n == "set" && c.size() == 3) {
        vars_[c[1]] = c[2];
      }
    }
    for (int t : nodes_)
      if (std::find(fixed_.begin(), fixed_.end(), t) == fixed_.end()) dof_[t] = static_cast<int>(dof_.size());
    for (const auto& e : elements) {
      EXPECT_EQ(e[1], "zeroLength");
      Element el;
      el.i = std::stoi(e[3]);
      el.j = std::stoi(e[4]);
      std::size_t k = 5;
      EXPECT_EQ(e[k], "-mat");
      for (++k; e[k] != "-dir"; ++k) el.mats.push_back(material(mats.at(std::stoi(e[k]))));
      for (++k; k < e.size(); ++k) EXPECT_EQ(e[k], "1") << "direction 1, the only one of a 1-D model";
      elements_.push_back(el);
    }
  }

  int dof(int node) const { return dof_.count(node) ? dof_.at(node) : -1; }
  std::size_t size() const { return dof_.size(); }
  const std::string& var(const std::string& name) const { return vars_.at(name); }

  /// Resisting force of every free dof at displacements x and velocities v, with tangents.
  void forces(const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd& f, Eigen::MatrixXd& k,
              Eigen::MatrixXd& c) const {
    const int n = static_cast<int>(size());
    f = Eigen::VectorXd::Zero(n), k = Eigen::MatrixXd::Zero(n, n), c = Eigen::MatrixXd::Zero(n, n);
    for (const auto& e : elements_) {
      // ZeroLength.cpp: strain = u(jNode) - u(iNode); force -stress on iNode, +stress on jNode.
      const int a = dof(e.i), b = dof(e.j);
      const double strain = (b >= 0 ? x(b) : 0.0) - (a >= 0 ? x(a) : 0.0);
      const double rate = (b >= 0 ? v(b) : 0.0) - (a >= 0 ? v(a) : 0.0);
      for (const auto& m : e.mats) {
        double s = 0, kt = 0, ct = 0;
        m.state(strain, rate, s, kt, ct);
        const int ids[2] = {a, b};
        const double sign[2] = {-1.0, 1.0};
        for (int p = 0; p < 2; ++p) {
          if (ids[p] < 0) continue;
          f(ids[p]) += sign[p] * s;
          for (int q = 0; q < 2; ++q)
            if (ids[q] >= 0) k(ids[p], ids[q]) += sign[p] * sign[q] * kt, c(ids[p], ids[q]) += sign[p] * sign[q] * ct;
        }
      }
    }
  }

  /// Runs the script's analysis loop; returns the deck displacement after every step of h.
  std::vector<double> run() {
    const int n = static_cast<int>(size());
    const double h = number(var("h")), t_end = number(var("tEnd"));
    const long nsteps = std::stol(var("nsteps"));
    Eigen::VectorXd m(n), x = Eigen::VectorXd::Zero(n), v = x, a = x;
    for (const auto& [node, d] : dof_) {
      m(d) = mass_.count(node) ? mass_.at(node) : 0.0;
      if (x0_.count(node)) x(d) = x0_.at(node);
      if (v0_.count(node)) v(d) = v0_.at(node);
      if (a0_.count(node)) a(d) = a0_.at(node);
    }
    std::vector<double> deck = {x(dof(1))};
    double t = 0.0;
    for (long k = 1; k <= nsteps; ++k) {
      const double t_next = k < nsteps ? static_cast<double>(k) * h : t_end;
      if (!advance(m, x, v, a, t, t_next - t, 0)) {
        ADD_FAILURE() << "no convergence at t = " << t << ", even in steps of h / 2^10";
        return deck;
      }
      deck.push_back(x(dof(1)));
    }
    return deck;
  }

 private:
  struct Material {
    std::string type;
    std::vector<double> p;
    void state(double e, double r, double& s, double& kt, double& ct) const {
      if (type == "Elastic") {  // ElasticMaterial.cpp: Epos for strain >= 0, Eneg below; + eta rate
        const double E = p[0], eta = p.size() > 1 ? p[1] : 0.0, En = p.size() > 2 ? p[2] : p[0];
        s = (e >= 0.0 ? E : En) * e + eta * r;
        kt = e > 0.0 ? E : e < 0.0 ? En : std::max(E, En);
        ct = eta;
      } else if (type == "Viscous") {  // ViscousMaterial.cpp: C |rate|^alpha sign(rate)
        EXPECT_EQ(p[1], 1.0) << "linear dashpots only";
        s = p[0] * r, kt = 0.0, ct = p[0];
      } else if (type == "ElasticPPGap") {  // EPPGapMaterial.cpp, fy < 0 branch, never yielding
        const double E = p[0], fy = p[1], gap = p[2];
        EXPECT_LT(fy, 0.0);
        EXPECT_LE(gap, 0.0);
        const bool closed = e < gap;
        EXPECT_GT(e, fy / E + gap) << "the gap material yielded";
        s = closed ? E * (e - gap) : 0.0, kt = closed ? E : 0.0, ct = 0.0;
      } else if (type == "ViscoelasticGap") {  // ViscoelasticGap.cpp: tangent K only
        const double K = p[0], C = p[1], gap = p[2];
        EXPECT_LE(gap, 0.0);
        const bool closed = e < gap;
        s = closed ? -(K * (-(e - gap)) + C * (-r)) : 0.0, kt = closed ? K : 0.0, ct = 0.0;
      } else {
        ADD_FAILURE() << "material " << type << " is not emulated";
      }
    }
  };
  struct Element {
    int i = 0, j = 0;
    std::vector<Material> mats;
  };

  static Material material(const std::vector<std::string>& c) {
    Material m{c[1], {}};
    for (std::size_t i = 3; i < c.size(); ++i) m.p.push_back(number(c[i]));
    return m;
  }

  void read_series(const std::vector<std::string>& c) {
    EXPECT_EQ(c[1], "Path");
    EXPECT_EQ(c[2], "1");
    for (std::size_t i = 3; i < c.size(); ++i) {
      if (c[i] == "-dt") dt_ = number(c[++i]);
      else if (c[i] == "-factor") factor_ = number(c[++i]);
      else if (c[i] == "-useLast") use_last_ = true;
      else if (c[i] == "-values") {
        std::istringstream in(c[++i]);
        std::string w;
        while (in >> w) values_.push_back(number(w));
      } else ADD_FAILURE() << "unexpected timeSeries option " << c[i];
    }
  }

  /// PathSeries.cpp getFactor.
  double ground(double t) const {
    const double incr = t / dt_;
    const long long i1 = static_cast<long long>(std::floor(incr)), i2 = i1 + 1;
    const long long size = static_cast<long long>(values_.size());
    if (i2 >= size) return use_last_ ? factor_ * values_.back() : 0.0;
    return factor_ * (values_[i1] + (values_[i2] - values_[i1]) * (incr - static_cast<double>(i1)));
  }

  /// The script's `advance`: a step that does not converge is reverted and taken as two
  /// halves, at most 10 times over.
  bool advance(const Eigen::VectorXd& m, Eigen::VectorXd& x, Eigen::VectorXd& v, Eigen::VectorXd& a, double& t,
               double dt, int level) {
    const Eigen::VectorXd xs = x, vs = v, as = a;
    if (step(m, x, v, a, t, dt)) {
      t += dt;
      return true;
    }
    x = xs, v = vs, a = as;  // revertToLastCommit
    ++halvings_;
    if (level >= 10) return false;
    return advance(m, x, v, a, t, dt / 2.0, level + 1) && advance(m, x, v, a, t, dt / 2.0, level + 1);
  }

 public:
  int halvings() const { return halvings_; }

 private:
  /// One step, as WilsonTheta.cpp / Newmark.cpp with NewtonRaphson and NormDispIncr (50
  /// iterations); false if it does not converge.
  bool step(const Eigen::VectorXd& m, Eigen::VectorXd& x, Eigen::VectorXd& v, Eigen::VectorXd& a, double t,
            double dt) const {
    const Eigen::VectorXd xt = x, vt = v, at = a;
    double c2 = 0, c3 = 0, t_load = t + dt;
    const bool wilson = integrator_ == "WilsonTheta";
    const double theta = wilson ? integrator_args_.at(0) : 0.0;
    if (wilson) {
      const double tau = theta * dt;
      c2 = 3.0 / tau, c3 = 6.0 / (tau * tau);
      v = -2.0 * vt - 0.5 * tau * at;
      a = -2.0 * at - 6.0 / tau * vt;
      t_load = t + tau;
    } else {
      EXPECT_EQ(integrator_, "Newmark");
      const double gamma = integrator_args_.at(0), beta = integrator_args_.at(1);
      c2 = gamma / (beta * dt), c3 = 1.0 / (beta * dt * dt);
      v = (1.0 - gamma / beta) * vt + dt * (1.0 - 0.5 * gamma / beta) * at;
      a = (1.0 - 0.5 / beta) * at - 1.0 / (beta * dt) * vt;
    }
    const Eigen::VectorXd p = -m * ground(t_load);
    Eigen::VectorXd f;
    Eigen::MatrixXd k, c;
    for (int it = 0;; ++it) {
      if (it == 50) return false;
      forces(x, v, f, k, c);
      const Eigen::VectorXd r = p - f - m.cwiseProduct(a);
      const Eigen::MatrixXd tangent = k + c2 * c + c3 * Eigen::MatrixXd(m.asDiagonal());
      const Eigen::VectorXd du = tangent.partialPivLu().solve(r);
      x += du, v += c2 * du, a += c3 * du;
      if (du.norm() <= 1e-10) break;
    }
    if (wilson) {
      a = at + (a - at) / theta;
      v = vt + 0.5 * dt * (a + at);
      x = xt + dt * vt + dt * dt / 6.0 * (a + 2.0 * at);
    }
    return true;
  }

  std::vector<int> nodes_, fixed_;
  std::map<int, double> mass_, x0_, v0_, a0_;
  std::map<int, int> dof_;
  std::vector<Element> elements_;
  std::vector<double> values_;
  double dt_ = 0.0, factor_ = 1.0;
  bool use_last_ = false;
  std::string integrator_;
  std::vector<double> integrator_args_;
  std::map<std::string, std::string> vars_;
  int halvings_ = 0;
};

/// Deck displacement of bridgepound's own run at the script's steps of dt.
std::vector<double> bridgepound_deck(const bp::model::BridgeSpec& b, ModelKind kind,
                                     const bp::motion::GroundMotion& record) {
  const auto a = bp::run::analyze(b, kind, record, true);
  const auto& h = a.result.history;
  std::vector<double> x;
  for (std::size_t r = 0; r < h.t_s.size(); ++r) x.push_back(h.x_m[r * h.dof + a.model.deck]);
  return x;
}

struct Agreement {
  double peak_ratio = 0, rms_rel = 0;
};

/// The emulated deck (every nsub-th row) against bridgepound's.
Agreement compare(const std::vector<double>& emulated, int nsub, const std::vector<double>& reference) {
  std::vector<double> e;
  for (std::size_t i = 0; i < emulated.size(); i += static_cast<std::size_t>(nsub)) e.push_back(emulated[i]);
  if (e.size() < reference.size()) e.push_back(emulated.back());  // the shortened last step
  EXPECT_EQ(e.size(), reference.size());
  double pe = 0, pr = 0, d2 = 0, r2 = 0;
  for (std::size_t i = 0; i < std::min(e.size(), reference.size()); ++i) {
    pe = std::max(pe, std::abs(e[i])), pr = std::max(pr, std::abs(reference[i]));
    d2 += (e[i] - reference[i]) * (e[i] - reference[i]), r2 += reference[i] * reference[i];
  }
  return {pe / pr, std::sqrt(d2 / r2)};
}

/// A bridge and record under which the deck hits both abutments many times.
bp::model::BridgeSpec pounding_bridge() {
  auto b = bptest::example_bridge();
  b.analysis.dt_s = 0.002;
  b.motion_duration_s = 4.0;
  return b;
}

bp::motion::GroundMotion pounding_record() {
  return bp::motion::builtin_motion("sine?amplitude=4&frequency=1.25&duration=4&dt=0.01");
}

// ------------------------------------------------------------------ golden files

TEST(Export, GoldenScriptsOfEachModel) {
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper}) {
    const std::string stem = "model" + std::to_string(static_cast<int>(kind));
    expect_golden(stem + ".tcl", golden_script(kind, os::Language::kTcl));
    expect_golden(stem + ".py", golden_script(kind, os::Language::kPython));
  }
}

TEST(Export, ScriptsAreStable) {
  // The same inputs give the same text (no time stamps, no addresses).
  EXPECT_EQ(golden_script(ModelKind::kClassicalImpact, os::Language::kTcl),
            golden_script(ModelKind::kClassicalImpact, os::Language::kTcl));
}

// ------------------------------------------------------------------ commands and signs

TEST(Export, EveryScriptHasTheModelTheRecordTheIntegratorAndTheRecorders) {
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper}) {
    const std::string s = golden_script(kind, os::Language::kTcl);
    SCOPED_TRACE(bp::model::model_name(kind));
    for (const char* line :
         {"\nwipe\nmodel basic -ndm 1 -ndf 1\n", "\nmass 1 800000.0\n", "\nfix 4 1\n",
          "\npattern UniformExcitation 1 1 -accel 1\n", "\ntimeSeries Path 1 -dt 0.01 -factor 1.0 -useLast -values {\n",
          "\nrecorder Node -file deck_disp.out -time -node 1 -dof 1 disp\n",
          "\nrecorder Node -file deck_vel.out -time -node 1 -dof 1 vel\n", "\nconstraints Plain\n", "\nnumberer Plain\n",
          "\nsystem BandGeneral\n", "\ntest NormDispIncr 1.0e-10 50\n", "\nalgorithm Newton\n",
          "\nintegrator WilsonTheta 1.4\n", "\nanalysis Transient\nrecord\n", "[analyze 1 $h]"})
      EXPECT_TRUE(contains(s, line)) << "'" << line << "' is not in the script";
    // The pier: Elastic k_p and a linear Viscous c_p in one zeroLength from the ground to the deck.
    const double cp = golden_bridge(kind).pier_damping();
    EXPECT_EQ(find(s, "uniaxialMaterial", "Elastic")[0], (std::vector<std::string>{"uniaxialMaterial", "Elastic", "1", "49300000.0"}));
    const auto visc = find(s, "uniaxialMaterial", "Viscous")[0];
    EXPECT_EQ(number(visc[3]), cp);
    EXPECT_EQ(visc[4], "1.0");
    EXPECT_EQ(find(s, "element")[0], (std::vector<std::string>{"element", "zeroLength", "1", "4", "1", "-mat", "1", "2", "-dir", "1", "1"}));
    if (kind == ModelKind::kClassicalImpact) {
      EXPECT_TRUE(contains(s, "\nrecorder Node -file abutment_disp.out -time -node 2 3 -dof 1 disp\n"));
      EXPECT_TRUE(contains(s, "MODEL 2 IS APPROXIMATED"));
      EXPECT_EQ(find(s, "fix").size(), 1u) << "only the ground is fixed";
    } else {
      EXPECT_EQ(find(s, "fix").size(), 3u) << "the ground and both abutments are fixed";
    }
  }
}

TEST(Export, AbutmentGapsAreNegativeAsOpenSeesCompressionGapsWant) {
  // EPPGapMaterial.cpp: with Fy < 0 the material acts for strain < gap (gap < 0) only, with
  // stress E (strain - gap). The left element (left abutment -> deck) has strain x_d and
  // closes at x_d < -g_L; the right one (deck -> right abutment) has strain -x_d, closing at
  // x_d > g_R.
  auto b = golden_bridge(ModelKind::kGapSpring);
  b.left.gap_m = 0.02;
  b.right.gap_m = 0.03;
  b.left.stiffness_N_per_m = 1.0e8;
  const std::string s = os::script(b, ModelKind::kGapSpring, bp::motion::builtin_motion(kGoldenSine));
  const auto gaps = find(s, "uniaxialMaterial", "ElasticPPGap");
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[0], (std::vector<std::string>{"uniaxialMaterial", "ElasticPPGap", "3", "100000000.0", "-1e+20", "-0.02"}));
  EXPECT_EQ(gaps[1], (std::vector<std::string>{"uniaxialMaterial", "ElasticPPGap", "4", "150000000.0", "-1e+20", "-0.03"}));
  const auto el = find(s, "element");
  ASSERT_EQ(el.size(), 3u);
  EXPECT_EQ(el[1], (std::vector<std::string>{"element", "zeroLength", "2", "2", "1", "-mat", "3", "-dir", "1"}));
  EXPECT_EQ(el[2], (std::vector<std::string>{"element", "zeroLength", "3", "1", "3", "-mat", "4", "-dir", "1"}));
}

TEST(Export, RestoringForceOnTheDeckIsPhysicsMd) {
  // The emulator's resisting force on the deck, from the exported elements and the OpenSees
  // sign conventions, equals physics.md's k_p x + c_p x' + f_R + f_L (+ the dampers in model 3).
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kEquivalentDamper}) {
    auto b = golden_bridge(kind);
    b.left.gap_m = 0.02;
    b.right.gap_m = 0.03;
    b.left.stiffness_N_per_m = 1.0e8;
    const double ceq = 2.0e6;
    const std::string s = os::script(b, kind, bp::motion::builtin_motion(kGoldenSine), golden_options(kind, os::Language::kTcl));
    Emulator emu(s);
    ASSERT_EQ(emu.size(), 1u);
    const double cp = b.pier_damping(), kp = b.pier_stiffness_N_per_m;
    for (double x : {-0.05, -0.021, -0.019, 0.0, 0.01, 0.029, 0.031, 0.06})
      for (double v : {-0.7, 0.0, 0.4}) {
        Eigen::VectorXd xv(1), vv(1), f;
        Eigen::MatrixXd k, c;
        xv << x, vv << v;
        emu.forces(xv, vv, f, k, c);
        double expected = kp * x + cp * v;
        const double damper = kind == ModelKind::kEquivalentDamper ? ceq : 0.0;
        if (x > 0.03) expected += 1.5e8 * (x - 0.03) + damper * v;
        if (x < -0.02) expected += 1.0e8 * (x + 0.02) + damper * v;
        EXPECT_NEAR(f(0), expected, 1e-6 * std::abs(expected) + 1e-6) << "x = " << x << ", v = " << v;
      }
  }
}

TEST(Export, Model2ContactAndSoilSigns) {
  auto b = golden_bridge(ModelKind::kClassicalImpact);
  b.left.tension_stiffness_N_per_m = 5.0e7;   // soil pulled away from the fill
  b.right.tension_stiffness_N_per_m = 7.0e7;
  b.left.restitution = 0.5;
  b.right.damping_N_s_per_m = 1.0e5;
  os::Options o;
  o.contact_stiffness_N_per_m = 1.0e10;
  const std::string s = os::script(b, ModelKind::kClassicalImpact, bp::motion::builtin_motion(kGoldenSine), o);
  // The soil: left E (strain = x_L >= 0, away from the fill) = kt_L, Eneg = k_L; right the other way.
  const auto el = find(s, "uniaxialMaterial", "Elastic");
  ASSERT_EQ(el.size(), 3u);
  EXPECT_EQ(el[1], (std::vector<std::string>{"uniaxialMaterial", "Elastic", "5", "50000000.0", "0.0", "150000000.0"}));
  EXPECT_EQ(el[2], (std::vector<std::string>{"uniaxialMaterial", "Elastic", "6", "150000000.0", "0.0", "70000000.0"}));
  const auto gaps = find(s, "uniaxialMaterial", "ViscoelasticGap");
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[0][2], "3");
  EXPECT_EQ(gaps[0][3], "10000000000.0");
  EXPECT_EQ(gaps[0][5], "-0.025");
  const double meff = 8e5 * 2e5 / 1e6;
  EXPECT_NEAR(number(gaps[0][4]), 2.0 * os::kelvin_damping_ratio(0.5) * std::sqrt(1e10 * meff), 1e-6);
  EXPECT_NEAR(number(gaps[1][4]), 2.0 * os::kelvin_damping_ratio(0.6) * std::sqrt(1e10 * meff), 1e-6);

  Emulator emu(s);
  ASSERT_EQ(emu.size(), 3u);
  const int L = emu.dof(2), D = emu.dof(1), R = emu.dof(3);
  const double kc = 1e10, cl = number(gaps[0][4]), cr = number(gaps[1][4]), kp = b.pier_stiffness_N_per_m,
               cp = b.pier_damping();
  struct State {
    double xl, xd, xr, vl, vd, vr;
  };
  for (const State st : {State{0.0, 0.0, 0.0, 0, 0, 0}, State{-0.01, 0.02, 0.001, 0.1, -0.3, 0.2},
                         State{0.004, -0.023, -0.002, -0.1, -0.5, 0.0}, State{0.001, 0.028, 0.002, 0.0, 0.8, -0.1}}) {
    Eigen::VectorXd x(3), v(3), f;
    Eigen::MatrixXd k, c;
    x(L) = st.xl, x(D) = st.xd, x(R) = st.xr, v(L) = st.vl, v(D) = st.vd, v(R) = st.vr;
    emu.forces(x, v, f, k, c);
    // physics.md model 2, with a Kelvin contact: penetration beyond d = 0, force lambda >= ... pushes apart.
    const double dl = 0.025 - (st.xl - st.xd), dr = 0.025 - (st.xd - st.xr);
    const double ll = dl < 0 ? kc * -dl + cl * (st.vl - st.vd) : 0.0;  // compressive contact force, left
    const double lr = dr < 0 ? kc * -dr + cr * (st.vd - st.vr) : 0.0;
    const double sl = st.xl < 0 ? 1.5e8 * st.xl : 5e7 * st.xl, sr = st.xr > 0 ? 1.5e8 * st.xr : 7e7 * st.xr;
    const double fd = kp * st.xd + cp * st.vd - ll + lr;  // the left contact pushes the deck right
    const double fl = sl + ll, fr = sr + 1e5 * st.vr - lr;
    EXPECT_NEAR(f(D), fd, 1e-6 * (std::abs(fd) + 1));
    EXPECT_NEAR(f(L), fl, 1e-6 * (std::abs(fl) + 1));
    EXPECT_NEAR(f(R), fr, 1e-6 * (std::abs(fr) + 1));
  }
}

TEST(Export, ContactLawsAsOpenSeesHasThem) {
  // Kelvin-Voigt: ViscoelasticGap with the bridge's impact stiffness and the law's dashpot,
  // the element `run --contact kelvin-voigt` integrates. Hertzdamp: ImpactMaterial fitted at
  // the largest penetration of bridgepound's own hertzdamp run (literature.md 1.7).
  auto b = pounding_bridge();
  b.left.impact_stiffness_N_per_m = b.right.impact_stiffness_N_per_m = 2.5e9;
  b.left.hertz_stiffness_N_per_m1_5 = b.right.hertz_stiffness_N_per_m1_5 = 2.75e10;
  const auto rec = pounding_record();
  os::Options o;
  o.contact = bp::contact::ContactLaw::kKelvinVoigt;
  const std::string kv = os::script(b, ModelKind::kClassicalImpact, rec, o);
  const auto gaps = find(kv, "uniaxialMaterial", "ViscoelasticGap");
  ASSERT_EQ(gaps.size(), 2u);
  const auto cm = bp::contact::build_contact_model(b, bp::contact::ContactLaw::kKelvinVoigt);
  EXPECT_EQ(number(gaps[0][3]), 2.5e9);
  EXPECT_EQ(number(gaps[0][4]), cm.elements[0].side == bp::model::Side::kLeft ? cm.elements[0].damping_N_s_per_m
                                                                              : cm.elements[1].damping_N_s_per_m);
  EXPECT_NE(kv.find("--contact kelvin-voigt"), std::string::npos);
  o.contact = bp::contact::ContactLaw::kHertzdamp;
  const std::string hd = os::script(b, ModelKind::kClassicalImpact, rec, o);
  const auto imp = find(hd, "uniaxialMaterial", "ImpactMaterial");
  ASSERT_EQ(imp.size(), 2u);
  b.motion_scale = 1.0;
  const auto a = bp::contact::analyze_contact(b, bp::contact::ContactLaw::kHertzdamp, rec, false);
  double dm = 0.0;
  for (const auto& ep : a.episodes)
    if (ep.side == bp::model::Side::kLeft) dm = std::max(dm, ep.max_penetration_m);
  ASSERT_GT(dm, 0.0) << "the sine drives the deck into the left abutment";
  const double kh = 2.75e10, e = *b.left.restitution, de = kh * std::pow(dm, 2.5) * (1 - e * e) / 2.5;
  EXPECT_NEAR(number(imp[0][3]), kh * std::sqrt(dm) + de / (0.1 * dm * dm), 1e-9 * number(imp[0][3]));
  EXPECT_NEAR(number(imp[0][4]), kh * std::sqrt(dm) - de / (0.9 * dm * dm), 1e-9 * number(imp[0][3]));
  EXPECT_NEAR(number(imp[0][5]), -0.1 * dm, 1e-15);
  EXPECT_EQ(number(imp[0][6]), -b.left.gap_m);
  o.penetration_m = 0.002;
  const auto given = find(os::script(b, ModelKind::kClassicalImpact, rec, o), "uniaxialMaterial", "ImpactMaterial");
  EXPECT_EQ(number(given[1][5]), -0.0002);
  // A law OpenSees has no material for, a contact law on model 1, and a stiffness given twice.
  o = {};
  o.contact = bp::contact::ContactLaw::kJankowski;
  EXPECT_THROW(os::script(b, ModelKind::kClassicalImpact, rec, o), bp::InputError);
  o.contact = bp::contact::ContactLaw::kKelvinVoigt;
  EXPECT_THROW(os::script(b, ModelKind::kGapSpring, rec, o), bp::InputError);
  o.contact_stiffness_N_per_m = 1e9;
  EXPECT_THROW(os::script(b, ModelKind::kClassicalImpact, rec, o), bp::InputError);
}

TEST(Export, KelvinDampingRatioOfLiterature) {
  // literature.md 1.3 and 8.
  EXPECT_NEAR(os::kelvin_damping_ratio(0.5), 0.2155, 5e-5);
  EXPECT_NEAR(os::kelvin_damping_ratio(0.6), 0.1605, 5e-5);
  EXPECT_NEAR(os::kelvin_damping_ratio(0.65), 0.1359, 5e-5);
  EXPECT_NEAR(os::kelvin_damping_ratio(0.7), 0.1128, 5e-5);
  EXPECT_NEAR(os::kelvin_damping_ratio(0.8), 0.0709, 5e-5);
  EXPECT_EQ(os::kelvin_damping_ratio(0.0), 1.0);
  EXPECT_EQ(os::kelvin_damping_ratio(1.0), 0.0);
}

TEST(Export, RecordInlineWithTheScaleAsFactorAndCutAtTheDuration) {
  auto b = golden_bridge(ModelKind::kGapSpring);
  b.motion_scale = -1.5;
  b.motion_duration_s = 0.105;
  const auto rec = bp::motion::builtin_motion(kGoldenSine);
  const std::string s = os::script(b, ModelKind::kGapSpring, rec);
  const auto ts = find(s, "timeSeries");
  ASSERT_EQ(ts.size(), 1u);
  const auto& c = ts[0];
  EXPECT_EQ(c[3], "-dt");
  EXPECT_EQ(number(c[4]), 0.01);
  EXPECT_EQ(c[5], "-factor");
  EXPECT_EQ(number(c[6]), -1.5);
  std::istringstream in(c.back());
  std::vector<double> v;
  for (std::string w; in >> w;) v.push_back(number(w));
  ASSERT_EQ(v.size(), 12u) << "samples 0 .. 11: the first at or after 0.105 s";
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i], rec.accel_m_s2[i]) << "sample " << i << " round-trips";
  EXPECT_EQ(find(s, "set", "tEnd")[0][2], "0.105");
  EXPECT_EQ(find(s, "set", "nsteps")[0][2], "21") << "0.105 / 0.005 = 21 steps";
}

TEST(Export, IntegratorsAsOpenSeesNamesThem) {
  auto b = golden_bridge(ModelKind::kGapSpring);
  const auto rec = bp::motion::builtin_motion(kGoldenSine);
  auto integrator = [&](bp::model::IntegratorKind k) {
    b.analysis.integrator = k;
    return find(os::script(b, ModelKind::kGapSpring, rec), "integrator")[0];
  };
  b.analysis.theta = 1.37;
  EXPECT_EQ(integrator(bp::model::IntegratorKind::kWilsonTheta), (std::vector<std::string>{"integrator", "WilsonTheta", "1.37"}));
  b.analysis.gamma = 0.6;
  b.analysis.beta = 0.3025;
  EXPECT_EQ(integrator(bp::model::IntegratorKind::kNewmark), (std::vector<std::string>{"integrator", "Newmark", "0.6", "0.3025"}))
      << "Newmark.cpp: gamma first, then beta";
  b.analysis.alpha = -0.1;
  EXPECT_EQ(integrator(bp::model::IntegratorKind::kHht), (std::vector<std::string>{"integrator", "HHT", "0.9"}))
      << "HHT.cpp: alpha_OpenSees = 1 + alpha";
  EXPECT_EQ(integrator(bp::model::IntegratorKind::kExact), (std::vector<std::string>{"integrator", "Newmark", "0.5", "0.25"}));
  b.analysis.integrator = bp::model::IntegratorKind::kExact;
  EXPECT_TRUE(contains(os::script(b, ModelKind::kGapSpring, rec), "exact integrator is exported as Newmark"));
}

TEST(Export, Model3UsesTheCalibratedDamperAndSaysWhatCannotBeExpressed) {
  auto b = golden_bridge(ModelKind::kEquivalentDamper);
  const auto rec = bp::motion::builtin_motion(kGoldenSine);
  os::Options o;
  o.calibration = golden_calibration();
  o.calibration->equivalent_damping_N_s_per_m = 3.25e6;
  std::string s = os::script(b, ModelKind::kEquivalentDamper, rec, o);
  const auto g = find(s, "uniaxialMaterial", "ViscoelasticGap");
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0], (std::vector<std::string>{"uniaxialMaterial", "ViscoelasticGap", "3", "150000000.0", "3250000.0", "-0.025"}));
  EXPECT_EQ(g[1][4], "3250000.0");
  EXPECT_TRUE(contains(s, "damper variant                 plain"));
  EXPECT_FALSE(contains(s, "COMPRESSION-ONLY"));
  // The compression-only variant cannot be expressed: the script says so.
  o.calibration->damper = bp::model::DamperVariant::kCompressionOnly;
  s = os::script(b, ModelKind::kEquivalentDamper, rec, o);
  EXPECT_TRUE(contains(s, "COMPRESSION-ONLY damper"));
  EXPECT_TRUE(contains(s, "cannot be expressed"));
  // A calibration that was not reached is flagged.
  o.calibration->reached = false;
  EXPECT_TRUE(contains(os::script(b, ModelKind::kEquivalentDamper, rec, o), "NOT REACHED"));
  // Without a calibration the bridge's own damper is used, each side its own.
  b.left.equivalent_damping_N_s_per_m = 1.0e6;
  b.right.equivalent_damping_N_s_per_m = 4.0e6;
  const auto g2 = find(os::script(b, ModelKind::kEquivalentDamper, rec), "uniaxialMaterial", "ViscoelasticGap");
  EXPECT_EQ(g2[0][4], "1000000.0");
  EXPECT_EQ(g2[1][4], "4000000.0");
}

TEST(Export, CalibrationFileIsRead) {
  const fs::path dir = fs::temp_directory_path() / ("bridgepound-export-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_file(dir / "good.json", R"({"equivalent_damping_N_s_m": 1234567.5, "damper": "compression-only", "reached": false})");
  const auto c = os::read_calibration((dir / "good.json").string());
  EXPECT_EQ(c.equivalent_damping_N_s_per_m, 1234567.5);
  EXPECT_EQ(c.damper, bp::model::DamperVariant::kCompressionOnly);
  EXPECT_FALSE(c.reached);
  write_file(dir / "nokey.json", R"({"roots": []})");
  write_file(dir / "negative.json", R"({"equivalent_damping_N_s_m": -1})");
  write_file(dir / "broken.json", "{");
  for (const char* bad : {"nokey.json", "negative.json", "broken.json", "absent.json"}) {
    try {
      os::read_calibration((dir / bad).string());
      ADD_FAILURE() << bad << " was accepted";
    } catch (const bp::InputError& e) {
      EXPECT_TRUE(contains(e.what(), bad)) << e.what();
    }
  }
  fs::remove_all(dir);
  // A calibration belongs to model 3 only.
  os::Options o;
  o.calibration = golden_calibration();
  EXPECT_THROW(os::script(golden_bridge(ModelKind::kGapSpring), ModelKind::kGapSpring,
                          bp::motion::builtin_motion(kGoldenSine), o),
               bp::InputError);
}

TEST(Export, Model2NeedsItsAbutmentMassesLikeARun) {
  auto b = golden_bridge(ModelKind::kClassicalImpact);
  b.left.mass_kg.reset();
  EXPECT_THROW(os::script(b, ModelKind::kClassicalImpact, bp::motion::builtin_motion(kGoldenSine)), bp::InputError);
}

TEST(Export, ZeroAbutmentStiffnessLeavesTheElementOut) {
  // ElasticPPGap with E = 0 would take E = |Fy| / 0.002 (EPPGapMaterial.cpp).
  auto b = golden_bridge(ModelKind::kGapSpring);
  b.left.stiffness_N_per_m = 0.0;
  const std::string s = os::script(b, ModelKind::kGapSpring, bp::motion::builtin_motion(kGoldenSine));
  EXPECT_EQ(find(s, "uniaxialMaterial", "ElasticPPGap").size(), 1u);
  EXPECT_TRUE(contains(s, "k_L = 0: no left abutment element"));
}

TEST(Export, InitialStateIsSetAfterTheElementsWithAccelerationsFromEquilibrium) {
  auto b = golden_bridge(ModelKind::kGapSpring);
  b.initial_deck_displacement_m = 0.03;  // beyond the right gap: that spring starts closed
  b.initial_deck_velocity_m_s = -0.2;
  const std::string s = os::script(b, ModelKind::kGapSpring, bp::motion::builtin_motion("sine?amplitude=2&frequency=2&duration=0.2&dt=0.01&phase=1"));
  const auto cmds = commands(s);
  std::size_t last_element = 0, first_set = cmds.size();
  for (std::size_t i = 0; i < cmds.size(); ++i) {
    if (cmds[i][0] == "element") last_element = i;
    if (cmds[i][0].rfind("setNode", 0) == 0) first_set = std::min(first_set, i);
  }
  EXPECT_LT(last_element, first_set) << "ZeroLength::setDomain would take a displaced state as its zero";
  EXPECT_EQ(number(find(s, "setNodeDisp")[0][3]), 0.03);
  EXPECT_EQ(number(find(s, "setNodeVel")[0][3]), -0.2);
  const double ag0 = 2.0 * std::sin(1.0);
  const double f = 4.93e7 * 0.03 + b.pier_damping() * -0.2 + 1.5e8 * (0.03 - 0.025);
  EXPECT_NEAR(number(find(s, "setNodeAccel")[0][3]), -ag0 - f / 8e5, 1e-12);
}

// ------------------------------------------------------------------ emulated runs

struct EmulatedCase {
  const char* name;
  ModelKind kind;
  bp::model::IntegratorKind integrator;
  double peak_tol, rms_tol;
};

TEST(Export, EmulatedScriptsFollowBridgepound) {
  const auto record = pounding_record();
  for (const EmulatedCase& k : {EmulatedCase{"model 1, Wilson theta", ModelKind::kGapSpring, bp::model::IntegratorKind::kWilsonTheta, 0.01, 0.03},
                                EmulatedCase{"model 1, Newmark", ModelKind::kGapSpring, bp::model::IntegratorKind::kNewmark, 0.01, 0.03},
                                EmulatedCase{"model 3, Wilson theta", ModelKind::kEquivalentDamper, bp::model::IntegratorKind::kWilsonTheta, 0.01, 0.03},
                                EmulatedCase{"model 2, Wilson theta (stiff contact)", ModelKind::kClassicalImpact, bp::model::IntegratorKind::kWilsonTheta, 0.02, 0.03}}) {
    SCOPED_TRACE(k.name);
    auto b = pounding_bridge();
    b.analysis.integrator = k.integrator;
    if (k.kind == ModelKind::kEquivalentDamper) b.left.equivalent_damping_N_s_per_m = b.right.equivalent_damping_N_s_per_m = 2.0e6;
    const std::string s = os::script(b, k.kind, record);
    Emulator emu(s);
    const auto deck = emu.run();
    const auto ref = bridgepound_deck(b, k.kind, record);
    const Agreement g = compare(deck, std::stoi(emu.var("nsub")), ref);
    BP_MEASURED("export emulated, %s: deck peak ratio %.4f, rms difference %.4f (nsub %s, %d halved steps)", k.name,
                g.peak_ratio, g.rms_rel, emu.var("nsub").c_str(), emu.halvings());
    EXPECT_NEAR(g.peak_ratio, 1.0, k.peak_tol);
    EXPECT_LT(g.rms_rel, k.rms_tol);
    double peak = 0;
    for (double x : ref) peak = std::max(peak, std::abs(x));
    EXPECT_GT(peak, 0.03) << "the deck must reach the abutments for this check to mean anything";
  }
}

TEST(Export, EmulatedModel2ApproachesTheClassicalImpactAsTheContactStiffens) {
  const auto record = pounding_record();
  const auto b = pounding_bridge();
  const auto ref = bridgepound_deck(b, ModelKind::kClassicalImpact, record);
  std::vector<double> errors;
  for (double factor : {10.0, 100.0, 1000.0}) {
    os::Options o;
    o.contact_stiffness_N_per_m = factor * 1.5e8;
    Emulator emu(os::script(b, ModelKind::kClassicalImpact, record, o));
    const Agreement g = compare(emu.run(), std::stoi(emu.var("nsub")), ref);
    BP_MEASURED("export emulated model 2, k_c = %g x the stiffest spring: peak ratio %.4f, rms difference %.4f "
                "(nsub %s, %d halved steps)",
                factor, g.peak_ratio, g.rms_rel, emu.var("nsub").c_str(), emu.halvings());
    errors.push_back(g.rms_rel);
  }
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
}

TEST(Export, EmulatedFreeVibrationFromTheInitialState) {
  // No ground motion: the deck starts at 0.5 m/s and hits the right abutment.
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact}) {
    SCOPED_TRACE(bp::model::model_name(kind));
    auto b = bptest::example_bridge();
    b.initial_deck_velocity_m_s = 0.5;
    b.analysis.dt_s = 0.002;
    const auto record = bptest::quiet(1.5, 0.01);
    Emulator emu(os::script(b, kind, record));
    const Agreement g = compare(emu.run(), std::stoi(emu.var("nsub")), bridgepound_deck(b, kind, record));
    BP_MEASURED("export emulated free vibration, %s: peak ratio %.4f, rms difference %.4f", bp::model::model_name(kind),
                g.peak_ratio, g.rms_rel);
    EXPECT_NEAR(g.peak_ratio, 1.0, kind == ModelKind::kGapSpring ? 0.01 : 0.02);
    EXPECT_LT(g.rms_rel, kind == ModelKind::kGapSpring ? 0.01 : 0.08);
  }
}

// ------------------------------------------------------------------ the scripts' languages

struct Shell {
  int status = -1;
  std::string out;
};

Shell sh(const std::string& cmd, const fs::path& dir) {
  const std::string full = "cd '" + dir.string() + "' && " + cmd + " >out.txt 2>&1 </dev/null";
  Shell r;
  const int raw = std::system(full.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = bptest::slurp(dir / "out.txt");
  return r;
}

bool have(const char* program) { return std::system((std::string("command -v ") + program + " >/dev/null 2>&1").c_str()) == 0; }

/// Stub OpenSees commands: analyze fails on its third call (to exercise the halving),
/// otherwise advances the time; the stub counts what it was given.
const char* kTclStub = R"(
set ::t 0.0
set ::calls 0
foreach cmd {wipe model node mass fix uniaxialMaterial element pattern setNodeDisp setNodeVel setNodeAccel
             recorder constraints numberer system test algorithm integrator analysis record} {
    proc $cmd {args} {}
}
proc timeSeries {args} {
    set i [lsearch $args -values]
    puts "values [llength [lindex $args [expr {$i + 1}]]]"
}
proc analyze {n h} {
    incr ::calls
    if {$::calls == 3} { return -3 }
    set ::t [expr {$::t + $n * $h}]
    return 0
}
proc getTime {} { return $::t }
source script.tcl
puts "calls $::calls"
)";

const char* kPyStub = R"(
import sys, types
calls = 0
t = 0.0
def analyze(n, h):
    global calls, t
    calls += 1
    if calls == 3:
        return -3
    t += n * h
    return 0
def getTime():
    return t
def timeSeries(*args):
    i = args.index('-values')
    n = 0
    for a in args[i + 1:]:
        if isinstance(a, str):
            break
        n += 1
    print('values', n)
ops = types.ModuleType('openseespy.opensees')
for name in ['wipe', 'model', 'node', 'mass', 'fix', 'uniaxialMaterial', 'element', 'pattern', 'setNodeDisp',
             'setNodeVel', 'setNodeAccel', 'recorder', 'constraints', 'numberer', 'system', 'test', 'algorithm',
             'integrator', 'analysis', 'record']:
    setattr(ops, name, lambda *a: 0)
ops.analyze, ops.getTime, ops.timeSeries = analyze, getTime, timeSeries
pkg = types.ModuleType('openseespy')
pkg.opensees = ops
sys.modules['openseespy'] = pkg
sys.modules['openseespy.opensees'] = ops
exec(compile(open('script.py').read(), 'script.py', 'exec'))
print('calls', calls)
)";

class ExportLanguages : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("bridgepound-export-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
            std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ExportLanguages, TclScriptsRunAgainstStubCommands) {
  if (!have("tclsh")) GTEST_SKIP() << "tclsh not found: the Tcl scripts' syntax is not checked";
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper}) {
    SCOPED_TRACE(bp::model::model_name(kind));
    const std::string s = golden_script(kind, os::Language::kTcl);
    write_file(dir_ / "script.tcl", s);
    write_file(dir_ / "stub.tcl", kTclStub);
    const Shell r = sh("tclsh stub.tcl", dir_);
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_TRUE(contains(r.out, "values 21\n")) << r.out;
    // The third analyze fails and is taken as two halves: one call more than the steps.
    const long nsteps = std::stol(find(s, "set", "nsteps")[0][2]);
    EXPECT_TRUE(contains(r.out, "calls " + std::to_string(nsteps + 2) + "\n")) << r.out;
    EXPECT_TRUE(contains(r.out, "analysis done: t = 0.2 s")) << r.out;
  }
}

TEST_F(ExportLanguages, PythonScriptsRunAgainstStubCommands) {
  if (!have("python3")) GTEST_SKIP() << "python3 not found: the Python scripts' syntax is not checked";
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper}) {
    SCOPED_TRACE(bp::model::model_name(kind));
    const std::string s = golden_script(kind, os::Language::kPython);
    write_file(dir_ / "script.py", s);
    write_file(dir_ / "stub.py", kPyStub);
    const Shell r = sh("python3 stub.py", dir_);
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_TRUE(contains(r.out, "values 21\n")) << r.out;
    long nsteps = 0;
    std::istringstream in(s);
    for (std::string line; std::getline(in, line);)
      if (line.rfind("NSTEPS = ", 0) == 0) nsteps = std::stol(line.substr(9));
    EXPECT_TRUE(contains(r.out, "calls " + std::to_string(nsteps + 2) + "\n")) << r.out;
    EXPECT_TRUE(contains(r.out, "analysis done: t = 0.2 s")) << r.out;
  }
}

// ------------------------------------------------------------------ the command line

class ExportCli : public ExportLanguages {
 protected:
  void SetUp() override {
    ExportLanguages::SetUp();
    if (!contains(sh("'" + std::string(BRIDGEPOUND_CLI) + "' --help", dir_).out, "\n  export "))
      GTEST_SKIP() << "`bridgepound export` is not wired into app/main.cpp yet (app/export_command.hpp says how)";
    write_file(dir_ / "bridge.toml", R"(title = "CLI export bridge"
[deck]
mass = 8.0e5
[pier]
stiffness = 4.93e7
damping_ratio = 0.05
[abutments]
gap = "25 mm"
stiffness = 1.5e8
mass = 2.0e5
restitution = 0.6
[motion]
source = "builtin:sine?amplitude=2&frequency=2&duration=0.2&dt=0.01"
[analysis]
dt = 0.005
)");
  }
  Shell cli(const std::string& args) { return sh("'" + std::string(BRIDGEPOUND_CLI) + "' " + args, dir_); }
};

TEST_F(ExportCli, WritesTheScriptToStdoutOrToANewFile) {
  Shell r = cli("export opensees bridge.toml --model 1");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.rfind("# bridgepound model 1 (gap-spring)", 0), 0u) << r.out.substr(0, 200);
  // The default integrator (exact) has no OpenSees counterpart: Newmark's average acceleration.
  EXPECT_TRUE(contains(r.out, "\nintegrator Newmark 0.5 0.25\n"));
  EXPECT_TRUE(contains(r.out, "exact integrator is exported as Newmark"));
  r = cli("export opensees bridge.toml --model 1 --integrator wilson-theta");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "\nintegrator WilsonTheta 1.4\n"));
  r = cli("export opensees bridge.toml --model 2 --python --out m2.py");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(contains(bptest::slurp(dir_ / "m2.py"), "import openseespy.opensees as ops"));
  // An existing file is never replaced: exit 2, the file untouched.
  write_file(dir_ / "keep.tcl", "mine\n");
  r = cli("export opensees bridge.toml --model 1 --out keep.tcl");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "--out")) << r.out;
  EXPECT_EQ(bptest::slurp(dir_ / "keep.tcl"), "mine\n");
}

TEST_F(ExportCli, CalibrationAndOverrides) {
  write_file(dir_ / "calibration.json", R"({"equivalent_damping_N_s_m": 2500000.0, "damper": "plain", "reached": true})");
  Shell r = cli("export opensees bridge.toml --model 3 --calibration calibration.json --dt 0.002 --set abutments.left.gap=0.03");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "\nuniaxialMaterial ViscoelasticGap 3 150000000.0 2500000.0 -0.03\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "set dt 0.002 ")) << r.out;
  r = cli("export opensees bridge.toml --model 1 --calibration calibration.json");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "model 3")) << r.out;
  r = cli("export opensees bridge.toml --model 2 --contact-stiffness \"1e10 N/m\"");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "ViscoelasticGap 3 10000000000.0 ")) << r.out;
  r = cli("export opensees bridge.toml --model 4");
  EXPECT_EQ(r.status, 2) << r.out;
}

}  // namespace

namespace {

/// The golden model-2 script of a bridge whose title tries to end the comment and run code.
std::string injected(os::Language language, const std::string& title) {
  auto b = golden_bridge(ModelKind::kClassicalImpact);
  b.title = title;
  return os::script(b, ModelKind::kClassicalImpact, bp::motion::builtin_motion(kGoldenSine),
                    golden_options(ModelKind::kClassicalImpact, language));
}

}  // namespace

TEST_F(ExportLanguages, ATitleThatTriesToRunCodeStaysAComment) {
  const std::string tcl_title = "x\nputs INJECTED\r\nexec touch injected.txt\nlast line ends \\";
  const std::string py_title = "x\nprint('INJECTED')\nopen('injected.txt', 'w')\u2028print('INJECTED')";
  if (have("tclsh")) {
    const std::string s = injected(os::Language::kTcl, tcl_title);
    EXPECT_FALSE(contains(s, "\nputs INJECTED")) << "the title's line break ends no comment";
    write_file(dir_ / "script.tcl", s);
    write_file(dir_ / "stub.tcl", kTclStub);
    const Shell r = sh("tclsh stub.tcl", dir_);
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_FALSE(contains(r.out, "INJECTED")) << r.out;
    EXPECT_FALSE(fs::exists(dir_ / "injected.txt"));
    // Nothing swallowed either (a trailing backslash would continue a Tcl comment): every step ran.
    EXPECT_TRUE(contains(r.out, "analysis done: t = 0.2 s")) << r.out;
  } else {
    std::printf("[ SKIPPED  ] tclsh not found: the Tcl script was not run\n");
  }
  if (have("python3")) {
    write_file(dir_ / "script.py", injected(os::Language::kPython, py_title));
    write_file(dir_ / "stub.py", kPyStub);
    const Shell r = sh("python3 stub.py", dir_);
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_FALSE(contains(r.out, "INJECTED")) << r.out;
    EXPECT_FALSE(fs::exists(dir_ / "injected.txt"));
    EXPECT_TRUE(contains(r.out, "analysis done")) << r.out;
  } else {
    std::printf("[ SKIPPED  ] python3 not found: the Python script was not run\n");
  }
}

namespace {

TEST(FuzzRegression, AMassFarTooLightForItsSpringIsAnInputErrorInTheExportAndTheRun) {
  // fuzz_export's finding E1: an abutment of 2e-5 kg on 1.5e8 N/m, and on the export's
  // contact spring, needs more than a million sub-steps of dt: refused, naming
  // analysis.dt, not a NumericalError.
  auto b = bptest::example_bridge();
  b.left.mass_kg = 2e-5;
  b.analysis.integrator = bp::model::IntegratorKind::kWilsonTheta;  // (the exact one does not sub-step)
  const auto record = bp::motion::builtin_motion("quiet?duration=0.1&dt=0.01");
  auto expect_refused = [](auto&& call, const char* what) {
    try {
      call();
      ADD_FAILURE() << what << ": accepted";
    } catch (const bp::InputError& e) {
      EXPECT_EQ(e.info().key, "analysis.dt") << what;
      EXPECT_NE(std::string(e.what()).find("a million sub-steps"), std::string::npos) << e.what();
    }
  };
  expect_refused([&] { os::script(b, ModelKind::kClassicalImpact, record, os::Options{}); }, "export");
  // The run has no contact spring (1000 x the soil's in the export): the same at 1e-9 kg.
  b.left.mass_kg = 1e-9;
  expect_refused([&] { bp::run::analyze(b, ModelKind::kClassicalImpact, record, false); }, "run");
}

}  // namespace
