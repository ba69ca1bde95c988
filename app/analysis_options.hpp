#pragma once
// Command-line options that set bridge-file keys (--motion, --dt, ...), shared by the
// commands that analyse a bridge: each becomes an override naming its option in messages.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "bridgepound/io/bridge_file.hpp"

namespace bridgepound::cli {

struct AnalysisOptions {
  std::string motion, duration, scale, dt, integrator, theta, gamma, beta, alpha;
  std::vector<std::string> sets;

  void add_to(CLI::App* app) {
    app->add_option("--motion", motion, "Ground motion: a record file or builtin:NAME (motion.source)");
    app->add_option("--duration", duration, "Seconds of the record to apply (motion.duration)");
    app->add_option("--scale", scale, "Factor on the record's accelerations (motion.scale)");
    app->add_option("--dt", dt, "Time step, s (analysis.dt; default: the record's)");
    app->add_option("--integrator", integrator,
                    "Integrator: exact (the default: converged at any dt that divides the record's), wilson-theta (the source study's), newmark or hht (analysis.integrator)");
    app->add_option("--theta", theta, "Wilson's theta, >= 1.37 (analysis.theta)");
    app->add_option("--gamma", gamma, "Newmark's gamma, default 0.5 (analysis.gamma)");
    app->add_option("--beta", beta, "Newmark's beta: 0.25 average, 1/6 linear acceleration (analysis.beta)");
    app->add_option("--alpha", alpha, "HHT's alpha in [-1/3, 0], default -0.05 (analysis.alpha)");
    app->add_option("--set", sets, "Override any bridge-file key: KEY=VALUE (repeatable)")->type_name("KEY=VALUE");
  }

  std::vector<io::Override> overrides() const {
    std::vector<io::Override> o;
    auto add = [&](const std::string& value, const char* key, const char* option) {
      if (!value.empty()) o.push_back({std::string(key) + "=" + value, std::string(option) + " " + value});
    };
    add(motion, "motion.source", "--motion");
    add(duration, "motion.duration", "--duration");
    add(scale, "motion.scale", "--scale");
    add(dt, "analysis.dt", "--dt");
    add(integrator, "analysis.integrator", "--integrator");
    add(theta, "analysis.theta", "--theta");
    add(gamma, "analysis.gamma", "--gamma");
    add(beta, "analysis.beta", "--beta");
    add(alpha, "analysis.alpha", "--alpha");
    for (const auto& s : sets) o.push_back({s, "--set " + s});
    return o;
  }
};

}  // namespace bridgepound::cli
