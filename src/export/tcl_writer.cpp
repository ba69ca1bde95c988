// The plan of an OpenSees script (plan.hpp) as Tcl, for the OpenSees interpreter.

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "plan.hpp"
#include "writer_text.hpp"

namespace bridgepound::opensees::detail {

namespace {

std::string join(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += " " + num(x);
  return s;
}

}  // namespace

std::string tcl(const Plan& p) {
  std::string o;
  comment_lines(o, p.header);
  o += "#\n# Run: OpenSees THIS_FILE.tcl\n\n";
  o += "wipe\nmodel basic -ndm 1 -ndf 1\n\n";
  o += "# Nodes (all at x = 0; one degree of freedom each), masses and supports\n";
  for (const auto& n : p.nodes) o += fmt::format("node {} 0.0\n", n.tag);
  for (const auto& n : p.nodes)
    if (n.mass_kg > 0.0) o += fmt::format("mass {} {}\n", n.tag, num(n.mass_kg));
  for (const auto& n : p.nodes)
    if (!(n.mass_kg > 0.0)) o += fmt::format("fix {} 1\n", n.tag);
  for (const auto& n : p.nodes) o += fmt::format("#   node {}: {}\n", n.tag, n.name);
  o += "\n# Materials\n";
  for (const auto& m : p.materials) {
    comment_lines(o, m.note);
    std::string flags;
    for (const std::string& f : m.flags) flags += " " + f;
    o += fmt::format("uniaxialMaterial {} {}{}{}\n", m.type, m.tag, join(m.args), flags);
  }
  o += "\n# Elements (zeroLength: deformation = u(jNode) - u(iNode))\n";
  comment_lines(o, p.element_note);
  for (const auto& e : p.elements) {
    comment_lines(o, e.note);
    std::vector<int> dirs(e.mats.size(), 1);
    o += fmt::format("element zeroLength {} {} {} -mat {} -dir {}\n", e.tag, e.i, e.j, join_ints(e.mats, " "),
                     join_ints(dirs, " "));
  }
  o += "\n";
  comment_lines(o, p.record_note);
  o += fmt::format("timeSeries Path 1 -dt {} -factor {} -useLast -values {{\n", num(p.record_dt), num(p.factor));
  for (std::size_t i = 0; i < p.values.size(); i += kValuesPerLine) {
    o += "   ";
    for (std::size_t k = i; k < std::min(p.values.size(), i + kValuesPerLine); ++k) o += " " + num(p.values[k]);
    o += "\n";
  }
  o += "}\npattern UniformExcitation 1 1 -accel 1\n\n";
  if (!p.initial.empty()) {
    comment_lines(o, p.initial_note);
    for (const auto& in : p.initial) {
      if (in.x != 0.0) o += fmt::format("setNodeDisp {} 1 {} -commit\n", in.node, num(in.x));
      if (in.v != 0.0) o += fmt::format("setNodeVel {} 1 {} -commit\n", in.node, num(in.v));
      if (in.a != 0.0) o += fmt::format("setNodeAccel {} 1 {} -commit\n", in.node, num(in.a));
    }
    o += "\n";
  }
  o += "# Recorders: a row at t = 0 (record below) and after every committed step\n";
  for (const auto& r : p.recorders)
    o += fmt::format("recorder Node -file {} -time -node {} -dof 1 {}\n", r.file, join_ints(r.nodes, " "), r.response);
  o += "\n# Analysis\n";
  comment_lines(o, p.integrator_note);
  o += "constraints Plain\nnumberer Plain\nsystem BandGeneral\ntest NormDispIncr 1.0e-10 50\nalgorithm Newton\n";
  o += fmt::format("integrator {}{}\n", p.integrator, join(p.integrator_args));
  o += "analysis Transient\nrecord\n\n";
  auto set = [&](const std::string& name, const std::string& value, const char* what) {
    o += fmt::format("{:<32};# {}\n", "set " + name + " " + value, what);
  };
  set("dt", num(p.dt), "analysis.dt, s");
  set("nsub", std::to_string(p.nsub), "sub-steps per dt");
  set("h", num(p.h), "dt / nsub, s");
  set("nsteps", std::to_string(p.nsteps), "steps of h; the last ends at tEnd");
  set("tEnd", num(p.end_s), "s");
  set("maxHalvings", std::to_string(kMaxHalvings), "halvings of a step that does not converge");
  o += "\n";
  o += "# One step of length h. Where Newton does not converge (a gap switching inside the step, say)\n";
  o += "# OpenSees reverts to the last committed state; the step is then taken as two halves,\n";
  o += "# recursively, at most maxHalvings times (down to h / 2^maxHalvings).\n";
  o += "proc advance {h level} {\n";
  o += "    if {[analyze 1 $h] == 0} { return 0 }\n";
  o += "    if {$level >= $::maxHalvings} { return -1 }\n";
  o += "    set half [expr {$h / 2.0}]\n";
  o += "    if {[advance $half [expr {$level + 1}]] != 0} { return -1 }\n";
  o += "    return [advance $half [expr {$level + 1}]]\n";
  o += "}\n\n";
  o += "# Step k ends at k h (the last at tEnd), bridgepound's time grid.\n";
  o += "for {set k 1} {$k <= $nsteps} {incr k} {\n";
  o += "    set tNext [expr {$k < $nsteps ? $k * $h : $tEnd}]\n";
  o += "    if {[advance [expr {$tNext - [getTime]}] 0] != 0} {\n";
  o += "        puts stderr \"no convergence at t = [getTime] s, even in steps of h / 2^$maxHalvings\"\n";
  o += "        wipe\n";
  o += "        exit 1\n";
  o += "    }\n";
  o += "}\n";
  o += "puts \"analysis done: t = [getTime] s\"\n";
  o += "wipe\n";
  return o;
}

}  // namespace bridgepound::opensees::detail
