#include "pneumarm/plot/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "pneumarm/input_error.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/interruption.hpp"

extern char** environ;

namespace pneumarm::plot {
namespace {

namespace fs = std::filesystem;

// a gnuplot single-quoted string
std::string Quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// a folder for gnuplot's inputs and outputs, removed with everything in it
class TempFolder {
 public:
  explicit TempFolder(const fs::path& parent) {
    static std::atomic<int> counter{0};
    path_ = parent / (".plots.tmp-" + std::to_string(::getpid()) + "-" +
                      std::to_string(counter++));
    std::error_code ec;
    fs::create_directories(path_, ec);
    if (ec) throw InputError(parent.string() + ": cannot create a folder here for the plots");
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// the script drawing `figures` into `folder`, with their data files written there
std::string WriteScript(const std::vector<Figure>& figures, const fs::path& folder) {
  std::ostringstream gp;
  gp << "cairo = strstrt(GPVAL_TERMINALS, 'pngcairo') > 0\n";
  int data_index = 0;
  for (const Figure& f : figures) {
    gp << "if (cairo) { set terminal pngcairo size " << f.width_px << "," << f.height_px
       << " font 'sans,10' } else { set terminal png size " << f.width_px << "," << f.height_px
       << " }\n";
    gp << "set output " << Quote((folder / f.file).string()) << "\n";
    gp << "set multiplot layout " << f.rows << "," << f.cols << " title " << Quote(f.title)
       << " font ',13'" << (f.title_enhanced ? "" : " noenhanced") << "\n";
    for (const Panel& p : f.panels) {
      if (p.curves.empty()) {
        gp << "set multiplot next\n";
        continue;
      }
      gp << "set title " << Quote(p.title) << "\nset xlabel 't [s]'\nset ylabel " << Quote(p.ylabel)
         << "\nset grid\nset key top right opaque box width 1.5 samplen 3\n";
      if (p.y_half_range > 0.0) {
        gp << "set yrange [" << -p.y_half_range << ":" << p.y_half_range << "]\n";
      } else {
        gp << "set yrange [*:*]\n";
      }
      gp << "plot ";
      for (std::size_t i = 0; i < p.curves.size(); ++i) {
        const Curve& c = p.curves[i];
        const fs::path data = folder / ("d" + std::to_string(data_index++) + ".dat");
        std::ofstream out(data);
        char line[64];
        for (const Point& pt : c.points) {
          std::snprintf(line, sizeof line, "%.9g %.9g\n", pt.first, pt.second);
          out << line;
        }
        if (!out) throw InputError(data.string() + ": cannot write plot data");
        gp << (i ? ", " : "") << Quote(data.string()) << " using 1:2 with lines " << c.style
           << " title " << Quote(c.label);
      }
      gp << "\n";
    }
    gp << "unset multiplot\nset output\n";
  }
  return gp.str();
}

// waits for the child `pid` to end, polling for a stop signal: on one, kills the
// child's process group, reaps it and throws config::Interrupted; returns the status
int WaitForChild(pid_t pid) {
  const timespec poll_interval{0, 10'000'000};  // 10 ms
  while (true) {
    int status = 0;
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) return status;
    if (done < 0 && errno != EINTR) throw std::runtime_error("waiting for gnuplot failed");
    if (const int signal_number = config::ReceivedStopSignal(); signal_number != 0) {
      ::kill(-pid, SIGKILL);  // its own group: gnuplot and anything it started
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      throw config::Interrupted(signal_number);
    }
    ::nanosleep(&poll_interval, nullptr);
  }
}

// runs gnuplot on `script` in `folder`, in a process group of its own (a terminal's
// Ctrl-C reaches pneumarm, which ends gnuplot itself); throws std::runtime_error with
// its messages unless it exits with status 0, config::Interrupted on a stop signal
void RunGnuplot(const fs::path& gnuplot, const fs::path& script, const fs::path& folder) {
  const fs::path log = folder / "gnuplot.log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string program = gnuplot.string();
  std::string argument = script.string();
  char* argv[] = {program.data(), argument.data(), nullptr};
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int spawn_error =
      posix_spawn(&pid, program.c_str(), &actions, &attributes, argv, environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) {
    throw std::runtime_error("cannot start " + program + ": " + std::strerror(spawn_error));
  }
  const int status = WaitForChild(pid);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::stringstream messages;
    messages << in.rdbuf();
    std::string text = messages.str();
    if (text.size() > 2000) text = "..." + text.substr(text.size() - 2000);
    const std::string how = WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                              : "was killed by a signal";
    throw std::runtime_error("gnuplot " + how + " on " + script.string() + ":\n" + text);
  }
}

// renames each of `files` gnuplot wrote into `from` to `dir`
std::vector<fs::path> MoveOutputs(const fs::path& from, const std::vector<std::string>& files,
                                  const fs::path& dir) {
  std::vector<fs::path> written;
  for (const std::string& file : files) {
    const fs::path source = from / file;
    if (!fs::is_regular_file(source) || fs::file_size(source) == 0) {
      throw std::runtime_error("gnuplot wrote no " + file);
    }
    const fs::path to = dir / file;
    std::error_code ec;
    fs::rename(source, to, ec);
    if (ec) throw InputError(to.string() + ": cannot move the finished plot into place");
    written.push_back(to);
  }
  return written;
}

}  // namespace

std::vector<std::size_t> MinMaxDecimation(const std::vector<double>& values,
                                          std::size_t max_points) {
  if (max_points < 2) throw InputError("MinMaxDecimation: max_points must be >= 2");
  const std::size_t n = values.size();
  std::vector<std::size_t> kept;
  if (n <= max_points) {
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(values[i])) kept.push_back(i);
    }
    return kept;
  }
  const std::size_t buckets = max_points / 2;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t first = b * n / buckets;
    const std::size_t last = (b + 1) * n / buckets;
    std::size_t lo = n;
    std::size_t hi = n;
    for (std::size_t i = first; i < last; ++i) {
      if (!std::isfinite(values[i])) continue;
      if (lo == n || values[i] < values[lo]) lo = i;
      if (hi == n || values[i] > values[hi]) hi = i;
    }
    if (lo == n) continue;
    kept.push_back(std::min(lo, hi));
    if (hi != lo) kept.push_back(std::max(lo, hi));
  }
  return kept;
}

fs::path FindGnuplot() {
  const char* path = std::getenv("PATH");
  const std::string dirs = path ? path : "";
  std::stringstream in(dirs);
  std::string entry;
  while (std::getline(in, entry, ':')) {
    if (entry.empty()) continue;
    const fs::path candidate = fs::path(entry) / "gnuplot";
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  throw InputError("gnuplot not found on PATH ('" + dirs +
                   "'): the plots need it; install the Debian package gnuplot-nox "
                   "(scripts/setup does)");
}

bool Figure::HasData() const {
  for (const Panel& p : panels) {
    if (!p.curves.empty()) return true;
  }
  return false;
}

std::vector<fs::path> DrawFigures(const fs::path& dir, const std::vector<Figure>& all) {
  const fs::path gnuplot = FindGnuplot();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the folder for the plots");
  std::vector<Figure> figures;
  for (const Figure& f : all) {
    if (f.HasData()) figures.push_back(f);
  }
  if (figures.empty()) return {};
  const TempFolder temp(dir);
  const fs::path script = temp.path() / "figures.gp";
  config::WriteFileAtomically(script, WriteScript(figures, temp.path()));
  RunGnuplot(gnuplot, script, temp.path());
  std::vector<std::string> files;
  for (const Figure& f : figures) files.push_back(f.file);
  return MoveOutputs(temp.path(), files, dir);
}

void WriteSignalFigure(const fs::path& file, const std::string& title,
                       const std::vector<SignalPanel>& panels) {
  const char* const styles[] = {kStyleReference, kStyleBlue, kStyleRed, kStyleOrangeDashed};
  std::vector<Panel> drawn;
  for (const SignalPanel& sp : panels) {
    Panel p{sp.title, sp.ylabel, {}, 0.0};
    for (std::size_t c = 0; c < sp.curves.size(); ++c) {
      const SignalCurve& sc = sp.curves[c];
      if (sc.t_s.size() != sc.values.size()) {
        throw InputError("WriteSignalFigure: curve '" + sc.label +
                                    "' has times and values of different lengths");
      }
      Curve curve{sc.label, styles[std::min<std::size_t>(c, 3)], {}};
      for (std::size_t i : MinMaxDecimation(sc.values, kMaxPointsPerCurve)) {
        curve.points.emplace_back(sc.t_s[i], sc.values[i]);
      }
      if (!curve.points.empty()) p.curves.push_back(std::move(curve));
    }
    drawn.push_back(std::move(p));
  }
  if (drawn.empty()) throw InputError(file.string() + ": no panel to plot");
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const int rows = static_cast<int>(drawn.size());
  const Figure figure{file.filename().string(), title, false, rows, 1, 1200, 350 + 350 * rows,
                      std::move(drawn)};
  if (!figure.HasData()) throw InputError(file.string() + ": no finite value to plot");
  DrawFigures(dir, {figure});
}

std::string GnuplotPngTerminal(int width_px, int height_px) {
  const std::string size = std::to_string(width_px) + "," + std::to_string(height_px);
  return "if (cairo) { set terminal pngcairo size " + size +
         " font 'sans,10' } else { set terminal png size " + size + " }\n";
}

std::vector<fs::path> RunGnuplotJob(const fs::path& dir, const std::string& script,
                                    const std::vector<GnuplotData>& data,
                                    const std::vector<std::string>& outputs) {
  const fs::path gnuplot = FindGnuplot();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the folder for the plots");
  const TempFolder temp(dir);
  for (const GnuplotData& d : data) config::WriteFileAtomically(temp.path() / d.name, d.text);
  const fs::path file = temp.path() / "job.gp";
  config::WriteFileAtomically(file, "cairo = strstrt(GPVAL_TERMINALS, 'pngcairo') > 0\ncd " +
                                        Quote(temp.path().string()) + "\n" + script);
  RunGnuplot(gnuplot, file, temp.path());
  return MoveOutputs(temp.path(), outputs, dir);
}

}  // namespace pneumarm::plot
