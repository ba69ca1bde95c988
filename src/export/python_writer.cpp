// The plan of an OpenSees script (plan.hpp) as Python, for OpenSeesPy.

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "plan.hpp"
#include "writer_text.hpp"

namespace bridgepound::opensees::detail {

namespace {

std::string py_args(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += ", " + num(x);
  return s;
}

}  // namespace

std::string python(const Plan& p) {
  std::string o;
  comment_lines(o, p.header);
  o += "#\n# Run: python3 THIS_FILE.py (needs OpenSeesPy: pip install openseespy)\n\n";
  o += "import sys\n\nimport openseespy.opensees as ops\n\n";
  o += "ops.wipe()\nops.model('basic', '-ndm', 1, '-ndf', 1)\n\n";
  o += "# Nodes (all at x = 0; one degree of freedom each), masses and supports\n";
  for (const auto& n : p.nodes) o += fmt::format("ops.node({}, 0.0)\n", n.tag);
  for (const auto& n : p.nodes)
    if (n.mass_kg > 0.0) o += fmt::format("ops.mass({}, {})\n", n.tag, num(n.mass_kg));
  for (const auto& n : p.nodes)
    if (!(n.mass_kg > 0.0)) o += fmt::format("ops.fix({}, 1)\n", n.tag);
  for (const auto& n : p.nodes) o += fmt::format("#   node {}: {}\n", n.tag, n.name);
  o += "\n# Materials\n";
  for (const auto& m : p.materials) {
    comment_lines(o, m.note);
    std::string flags;
    for (const std::string& f : m.flags) flags += ", '" + f + "'";
    o += fmt::format("ops.uniaxialMaterial('{}', {}{}{})\n", m.type, m.tag, py_args(m.args), flags);
  }
  o += "\n# Elements (zeroLength: deformation = u(jNode) - u(iNode))\n";
  comment_lines(o, p.element_note);
  for (const auto& e : p.elements) {
    comment_lines(o, e.note);
    std::vector<int> dirs(e.mats.size(), 1);
    o += fmt::format("ops.element('zeroLength', {}, {}, {}, '-mat', {}, '-dir', {})\n", e.tag, e.i, e.j,
                     join_ints(e.mats, ", "), join_ints(dirs, ", "));
  }
  o += "\n";
  comment_lines(o, p.record_note);
  o += "accel = [\n";
  for (std::size_t i = 0; i < p.values.size(); i += kValuesPerLine) {
    o += "   ";
    for (std::size_t k = i; k < std::min(p.values.size(), i + kValuesPerLine); ++k) o += " " + num(p.values[k]) + ",";
    o += "\n";
  }
  o += "]\n";
  o += fmt::format("ops.timeSeries('Path', 1, '-dt', {}, '-values', *accel, '-factor', {}, '-useLast')\n",
                   num(p.record_dt), num(p.factor));
  o += "ops.pattern('UniformExcitation', 1, 1, '-accel', 1)\n\n";
  if (!p.initial.empty()) {
    comment_lines(o, p.initial_note);
    for (const auto& in : p.initial) {
      if (in.x != 0.0) o += fmt::format("ops.setNodeDisp({}, 1, {}, '-commit')\n", in.node, num(in.x));
      if (in.v != 0.0) o += fmt::format("ops.setNodeVel({}, 1, {}, '-commit')\n", in.node, num(in.v));
      if (in.a != 0.0) o += fmt::format("ops.setNodeAccel({}, 1, {}, '-commit')\n", in.node, num(in.a));
    }
    o += "\n";
  }
  o += "# Recorders: a row at t = 0 (record below) and after every committed step\n";
  for (const auto& r : p.recorders)
    o += fmt::format("ops.recorder('Node', '-file', '{}', '-time', '-node', {}, '-dof', 1, '{}')\n", r.file,
                     join_ints(r.nodes, ", "), r.response);
  o += "\n# Analysis\n";
  comment_lines(o, p.integrator_note);
  o += "ops.constraints('Plain')\nops.numberer('Plain')\nops.system('BandGeneral')\n";
  o += "ops.test('NormDispIncr', 1.0e-10, 50)\nops.algorithm('Newton')\n";
  o += fmt::format("ops.integrator('{}'{})\n", p.integrator, py_args(p.integrator_args));
  o += "ops.analysis('Transient')\nops.record()\n\n";
  auto set = [&](const std::string& name, const std::string& value, const char* what) {
    o += fmt::format("{:<32}# {}\n", name + " = " + value, what);
  };
  set("DT", num(p.dt), "analysis.dt, s");
  set("NSUB", std::to_string(p.nsub), "sub-steps per dt");
  set("H", num(p.h), "dt / nsub, s");
  set("NSTEPS", std::to_string(p.nsteps), "steps of H; the last ends at T_END");
  set("T_END", num(p.end_s), "s");
  set("MAX_HALVINGS", std::to_string(kMaxHalvings), "halvings of a step that does not converge");
  o += "\n\n";
  o += "def advance(h, level=0):\n";
  o += "    \"\"\"One step of length h. Where Newton does not converge (a gap switching inside the step,\n";
  o += "    say) OpenSees reverts to the last committed state; the step is then taken as two halves,\n";
  o += "    recursively, at most MAX_HALVINGS times (down to h / 2**MAX_HALVINGS).\"\"\"\n";
  o += "    if ops.analyze(1, h) == 0:\n";
  o += "        return True\n";
  o += "    if level >= MAX_HALVINGS:\n";
  o += "        return False\n";
  o += "    return advance(h / 2.0, level + 1) and advance(h / 2.0, level + 1)\n\n\n";
  o += "# Step k ends at k H (the last at T_END), bridgepound's time grid.\n";
  o += "for k in range(1, NSTEPS + 1):\n";
  o += "    t_next = k * H if k < NSTEPS else T_END\n";
  o += "    if not advance(t_next - ops.getTime()):\n";
  o += "        ops.wipe()\n";
  o += "        sys.exit(f'no convergence at t = {ops.getTime()} s, even in steps of H / 2**{MAX_HALVINGS}')\n";
  o += "print(f'analysis done: t = {ops.getTime()} s')\n";
  o += "ops.wipe()\n";
  return o;
}

}  // namespace bridgepound::opensees::detail
