#include "bridgepound/report/plot.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace bridgepound::report {

namespace fs = std::filesystem;

namespace {

/// A text for a double-quoted gnuplot string: backslashes and double quotes escaped, a line
/// break kept as gnuplot's "\n", other control characters turned into spaces.
std::string gp_string(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out += '"';
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += ' ';
    } else {
      out += c;
    }
  }
  out += '"';
  return out;
}

/// One line for a comment in the .dat file.
std::string comment_text(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return out;
}

/// A fragment that is pasted into the script as gnuplot syntax (key position, style,
/// dashtype) must stay within its one command.
void check_fragment(std::string_view what, std::string_view value) {
  for (const char c : value) {
    if (c == ';' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      throw std::invalid_argument(fmt::format("plot: {} \"{}\" contains a character that "
                                              "cannot go into a gnuplot command",
                                              what, comment_text(value)));
    }
  }
}

void append_number(std::string& out, double v) {
  if (std::isfinite(v)) {
    fmt::format_to(std::back_inserter(out), "{:.17g}", v);
  } else {
    out += "NaN";  // gnuplot treats NaN as undefined and skips the point
  }
}

void validate(const Figure& figure) {
  if (figure.name.empty()) throw std::invalid_argument("plot: the figure has no name");
  if (figure.name.find('/') != std::string::npos ||
      figure.name.find('\0') != std::string::npos || figure.name == "." ||
      figure.name == "..") {
    throw std::invalid_argument("plot: figure name \"" + comment_text(figure.name) +
                                "\" must be a plain file stem");
  }
  if (figure.series.empty()) {
    throw std::invalid_argument("plot: figure \"" + figure.name + "\" has no series");
  }
  if (figure.width_px <= 0 || figure.height_px <= 0) {
    throw std::invalid_argument(fmt::format("plot: figure \"{}\" has size {}x{} px",
                                            figure.name, figure.width_px, figure.height_px));
  }
  check_fragment("key", figure.key);
  for (const Series& s : figure.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument(fmt::format(
          "plot: series \"{}\" of figure \"{}\" has {} x values but {} y values",
          comment_text(s.title), figure.name, s.x.size(), s.y.size()));
    }
    if (!s.y2.empty() && s.y2.size() != s.x.size())
      throw std::invalid_argument(fmt::format("plot: the band \"{}\" of figure \"{}\" has {} x values but {} y2 values",
                                              comment_text(s.title), figure.name, s.x.size(), s.y2.size()));
    check_fragment("style", s.style);
    check_fragment("dash", s.dash);
    check_fragment("color", s.color);
  }
}

std::string dat_text(const Figure& figure) {
  std::string out;
  for (std::size_t i = 0; i < figure.series.size(); ++i) {
    const Series& s = figure.series[i];
    if (i > 0) out += "\n\n";
    out += "# ";
    out += comment_text(s.title);
    out += '\n';
    // A block without a data row would merge with the next one and shift every later
    // index; an empty series keeps its place with one undefined point.
    if (s.x.empty()) out += s.y2.empty() ? "NaN NaN\n" : "NaN NaN NaN\n";
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      append_number(out, s.x[k]);
      out += ' ';
      append_number(out, s.y[k]);
      if (!s.y2.empty()) {
        out += ' ';
        append_number(out, s.y2[k]);
      }
      out += '\n';
    }
  }
  return out;
}

std::string gp_text(const Figure& figure) {
  const std::string dat = gp_string(figure.name + ".dat");
  std::string out;
  auto line = [&out](std::string_view text) {
    out += text;
    out += '\n';
  };
  line(fmt::format("# {} -- drawn by bridgepound.", comment_text(figure.name)));
  line(fmt::format("# Run `gnuplot {}.gp` in this folder to redraw {}.png from {}.dat.",
                   comment_text(figure.name), comment_text(figure.name),
                   comment_text(figure.name)));
  line("set encoding utf8");
  line(fmt::format("set terminal pngcairo size {},{} enhanced font \"Sans,11\"",
                   figure.width_px, figure.height_px));
  line(fmt::format("set output {}", gp_string(figure.name + ".png")));
  line(fmt::format("set title {}", gp_string(figure.title)));
  line(fmt::format("set xlabel {}", gp_string(figure.xlabel)));
  line(fmt::format("set ylabel {}", gp_string(figure.ylabel)));
  line("set grid");
  if (!figure.xtic_labels.empty()) {
    std::string tics;
    for (std::size_t i = 0; i < figure.xtic_labels.size(); ++i)
      tics += fmt::format("{}{} {}", i ? ", " : "", gp_string(figure.xtic_labels[i]), i + 1);
    line(fmt::format("set xtics ({}) rotate by -20", tics));
    line(fmt::format("set xrange [0.4:{}]", static_cast<double>(figure.xtic_labels.size()) + 0.6));
  } else {
    line("set mxtics");
  }
  if (figure.box_width > 0.0) {
    line(fmt::format("set boxwidth {} absolute", figure.box_width));
    line("set style fill solid 0.6 border -1");
  }
  line("set mytics");
  if (figure.key.empty() || figure.key == "off" || figure.key == "none") {
    line("unset key");
  } else {
    line(fmt::format("set key {} box opaque", figure.key));
  }
  if (figure.logx) {
    line("set logscale x");
    line("set format x \"%g\"");
  }
  if (figure.logy) {
    line("set logscale y");
    line("set format y \"%g\"");
  }
  // Autoscaled, with a little room above and below so no curve runs along the border.
  if (!figure.logy) line("set offsets 0, 0, graph 0.05, graph 0.05");
  out += "plot ";
  for (std::size_t i = 0; i < figure.series.size(); ++i) {
    const Series& s = figure.series[i];
    if (i > 0) out += ", \\\n     ";
    if (!s.y2.empty())
      out += fmt::format("{} index {} using 1:2:3 with filledcurves fs transparent solid 0.2 noborder", dat, i);
    else
      out += fmt::format("{} index {} using 1:2 with {} lw 2", dat, i,
                         s.style.empty() ? std::string("lines") : s.style);
    if (!s.dash.empty()) out += fmt::format(" dt {}", s.dash);
    if (!s.color.empty()) out += fmt::format(" lc rgb {}", gp_string(s.color));
    out += s.title.empty() ? std::string(" notitle") : fmt::format(" title {}", gp_string(s.title));
  }
  out += '\n';
  line("unset output");
  return out;
}

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("plot: cannot write " + file.string());
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw std::runtime_error("plot: failed writing " + file.string());
}

struct RunResult {
  bool started = false;   ///< the program could be executed at all
  int exit_code = -1;     ///< exit status, or -1 when killed by a signal
  std::string errors;     ///< what it wrote to stderr
};

/// Runs `args` (looked up in PATH) in `dir`, with stdin and stdout on /dev/null and stderr
/// collected. No shell is involved, so nothing needs quoting.
RunResult run_program(const std::vector<std::string>& args, const std::optional<fs::path>& dir) {
  RunResult result;
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string dir_str = dir ? dir->string() : std::string();

  int err_pipe[2];
  if (pipe(err_pipe) != 0) {
    result.errors = std::string("pipe: ") + std::strerror(errno);
    return result;
  }
  // Reports an exec failure from the child to the parent; closed on a successful exec.
  int exec_pipe[2];
  if (pipe(exec_pipe) != 0) {
    result.errors = std::string("pipe: ") + std::strerror(errno);
    close(err_pipe[0]);
    close(err_pipe[1]);
    return result;
  }
  // Close-on-exec everywhere: the child's stderr is a dup2 copy (which drops the flag), and
  // other threads that fork meanwhile must not inherit these ends.
  for (int fd : {err_pipe[0], err_pipe[1], exec_pipe[0], exec_pipe[1]}) {
    fcntl(fd, F_SETFD, FD_CLOEXEC);
  }

  const pid_t pid = fork();
  if (pid < 0) {
    result.errors = std::string("fork: ") + std::strerror(errno);
    for (int fd : {err_pipe[0], err_pipe[1], exec_pipe[0], exec_pipe[1]}) close(fd);
    return result;
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls from here on.
    close(err_pipe[0]);
    close(exec_pipe[0]);
    const int null_fd = open("/dev/null", O_RDWR);
    if (null_fd >= 0) {
      dup2(null_fd, STDIN_FILENO);
      dup2(null_fd, STDOUT_FILENO);
      if (null_fd > STDERR_FILENO) close(null_fd);
    }
    dup2(err_pipe[1], STDERR_FILENO);
    close(err_pipe[1]);
    int failure = 0;
    if (!dir_str.empty() && chdir(dir_str.c_str()) != 0) {
      failure = errno;
    } else {
      execvp(argv[0], argv.data());
      failure = errno;
    }
    [[maybe_unused]] const ssize_t n = write(exec_pipe[1], &failure, sizeof failure);
    _exit(127);
  }

  close(err_pipe[1]);
  close(exec_pipe[1]);
  char buf[4096];
  for (;;) {
    const ssize_t n = read(err_pipe[0], buf, sizeof buf);
    if (n > 0) {
      if (result.errors.size() < (1u << 16)) result.errors.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(err_pipe[0]);
  int failure = 0;
  ssize_t got = 0;
  do {
    got = read(exec_pipe[0], &failure, sizeof failure);
  } while (got < 0 && errno == EINTR);
  close(exec_pipe[0]);

  int status = 0;
  pid_t w = 0;
  do {
    w = waitpid(pid, &status, 0);
  } while (w < 0 && errno == EINTR);

  if (got == static_cast<ssize_t>(sizeof failure)) {
    result.errors = fmt::format("cannot run {}{}: {}", args.front(),
                                dir_str.empty() ? std::string() : " in " + dir_str,
                                std::strerror(failure));
    return result;
  }
  result.started = true;
  if (w == pid && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  return result;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace

bool gnuplot_available() {
  static const bool available = [] {
    const RunResult r = run_program({"gnuplot", "-e", "set terminal pngcairo"}, std::nullopt);
    return r.started && r.exit_code == 0;
  }();
  return available;
}

void write_plot_files(const Figure& figure, const fs::path& dir) {
  validate(figure);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("plot: cannot create " + dir.string() + ": " + ec.message());
  write_file(dir / (figure.name + ".dat"), dat_text(figure));
  write_file(dir / (figure.name + ".gp"), gp_text(figure));
}

fs::path plot(const Figure& figure, const fs::path& dir) {
  write_plot_files(figure, dir);
  const fs::path script = dir / (figure.name + ".gp");
  const fs::path png = dir / (figure.name + ".png");
  // A picture left from an earlier run must not pass for this one.
  std::error_code ec;
  fs::remove(png, ec);
  if (ec) throw std::runtime_error("plot: cannot replace " + png.string() + ": " + ec.message());

  // gnuplot would read a script name starting with '-' as an option.
  std::string script_arg = figure.name + ".gp";
  if (script_arg.front() == '-') script_arg = "./" + script_arg;
  const RunResult r = run_program({"gnuplot", script_arg}, dir);
  auto fail = [&](std::string msg) -> std::runtime_error {
    // gnuplot opens the output at `set output`: drop what a failed run left behind.
    std::error_code ignored;
    fs::remove(png, ignored);
    if (const std::string e = trimmed(r.errors); !e.empty()) msg += ":\n" + e;
    return std::runtime_error(msg);
  };
  if (!r.started) throw fail("plot: gnuplot is not available to draw " + script.string());
  if (r.exit_code != 0) {
    throw fail("plot: gnuplot " +
               (r.exit_code < 0 ? std::string("was killed")
                                : fmt::format("exited with status {}", r.exit_code)) +
               " on " + script.string());
  }
  const auto size = fs::file_size(png, ec);
  if (ec || size == 0) {
    throw fail("plot: gnuplot ran " + script.string() + " but made no " + png.string());
  }
  return png;
}

std::string literal(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '_' || c == '^' ? std::string("\\") + c : std::string(1, c);
  return out;
}

}  // namespace bridgepound::report
