// What a user sees on stderr during a long run: on a terminal one progress
// line redrawn in place (a few times a second, never a line per curve) and a
// summary line at the end; off the terminal and with --quiet no progress
// line, the summary still. The terminal is a real pseudo-terminal (forkpty),
// as `script` or tmux would give.
#include "support.hpp"

#include <chrono>

#include <pty.h>
#include <sys/wait.h>
#include <termios.h>

namespace {

struct TerminalRun {
  int exit_code = -1;
  std::string screen;  ///< every byte the terminal received, escapes included
  double seconds = 0.0;
};

/// Runs the CLI with stdin, stdout and stderr on a pseudo-terminal.
TerminalRun run_on_terminal(const std::vector<std::string>& args) {
  std::vector<std::string> words{CORNERING_CLI};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  struct winsize size {};
  size.ws_row = 40;
  size.ws_col = 120;
  const auto start = std::chrono::steady_clock::now();
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, &size);
  if (pid < 0) throw std::runtime_error("forkpty failed");
  if (pid == 0) {
    ::execv(CORNERING_CLI, argv.data());
    ::_exit(127);
  }
  TerminalRun r;
  char buffer[4096];
  for (;;) {
    const ssize_t got = ::read(master, buffer, sizeof buffer);
    if (got > 0) {
      r.screen.append(buffer, static_cast<std::size_t>(got));
    } else if (got < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO: the child closed its side
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 1000;
  return r;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

}  // namespace

TEST_CASE("progress: a study on a terminal shows one line redrawn in place, then a summary", "[progress][cli]") {
  test::TempDir dir;
  const std::string csv = dir.file("study.csv");
  // 1500 variants: about a second here, several seconds under the sanitizers.
  const TerminalRun r =
      run_on_terminal({"sweep", "--speed", "20", "--vary", "body.mass=1000:1500:1500", "--jobs", "1", "-o", csv});
  CAPTURE(r.screen.size() > 3000 ? r.screen.substr(r.screen.size() - 3000) : r.screen);
  REQUIRE(r.exit_code == 0);
  // Redrawn in place: each drawing starts with a carriage return and an
  // erase-line; it names the command, the count, the rate, elapsed and ETA.
  const std::size_t drawings = count(r.screen, "\r\033[Ksweep  ");
  CHECK(drawings >= 1);
  CHECK(r.screen.find("/1500 curves  ") != std::string::npos);
  CHECK(r.screen.find("/s  elapsed 0:0") != std::string::npos);
  CHECK(r.screen.find("  ETA ") != std::string::npos);
  // At most five drawings a second (the first after 0.2 s), one per 0.2 s.
  CHECK(static_cast<double>(drawings) <= r.seconds / 0.2 + 1.0);
  // No line per curve: one line of the terminal for the whole study, and the
  // summary after the progress line is cleared, on a line of its own.
  CHECK(r.screen.find("curve 7 (") == std::string::npos);
  CHECK(count(r.screen, "\n") == 1);
  const std::size_t summary = r.screen.find("cornering sweep: 1500 curves of 1500 variants, ");
  REQUIRE(summary != std::string::npos);
  CHECK(r.screen.rfind("\r\033[K", summary) == summary - 4);
  CHECK(r.screen.find("all complete; ", summary) != std::string::npos);
  CHECK(r.screen.substr(r.screen.size() - 3) == "s\r\n");  // the terminal's newline
  // The CSV is whole: 1500 curves.
  const test::Csv table = test::parse_csv(test::read_file(csv));
  REQUIRE_FALSE(table.rows.empty());
  CHECK(table.rows.back()[table.column("curve")] == "1499");
}

TEST_CASE("progress: --quiet and a file draw no progress line, and both keep the summary", "[progress][cli]") {
  test::TempDir dir;
  const std::vector<std::string> study = {"sweep", "--speed", "20", "--vary", "body.mass=1000:1500:400",
                                          "-o",    dir.file("q.csv")};
  std::vector<std::string> quiet = study;
  quiet.push_back("--quiet");
  const TerminalRun t = run_on_terminal(quiet);
  CAPTURE(t.screen);
  CHECK(t.exit_code == 0);
  CHECK(t.screen.find('\r') == t.screen.size() - 2);  // only the terminal's own \r\n
  CHECK(t.screen.find("\033[") == std::string::npos);
  CHECK(t.screen.rfind("cornering sweep: 400 curves of 400 variants, ", 0) == 0);

  const test::CliResult f = test::run_cli(study);  // stderr to a file
  CAPTURE(f.err);
  CHECK(f.exit_code == 0);
  CHECK(f.err.find('\r') == std::string::npos);
  CHECK(f.err.find("\033[") == std::string::npos);
  CHECK(f.err.rfind("cornering sweep: 400 curves of 400 variants, ", 0) == 0);
  CHECK(count(f.err, "\n") == 1);

  const test::CliResult s = test::run_cli({"solve", "--speed", "20", "--ay", "2,4", "--vary",
                                           "body.mass=1000:1500:50", "-o", dir.file("s.csv")});
  CAPTURE(s.err);
  CHECK(s.exit_code == 0);
  CHECK(s.err.rfind("cornering solve: 100 of 100 steady states solved (50 variants); ", 0) == 0);
}

TEST_CASE("progress: a short sweep reports each curve and draws no progress line", "[progress][cli]") {
  test::TempDir dir;
  const TerminalRun r = run_on_terminal({"sweep", "--speed", "15,25", "-o", dir.file("two.csv")});
  CAPTURE(r.screen);
  CHECK(r.exit_code == 0);
  CHECK(r.screen.find("curve 0 (speed u = 15 m/s): ") == 0);
  CHECK(r.screen.find("\r\ncurve 1 (speed u = 25 m/s): ") != std::string::npos);
  CHECK(r.screen.find("\033[") == std::string::npos);
  CHECK(r.screen.find("cornering sweep:") == std::string::npos);  // the two lines are the summary
}
