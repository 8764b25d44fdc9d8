// Nothing lost, nothing clobbered. SIGTERM or SIGINT in the middle of a long
// sweep must leave a valid CSV of every point solved so far, exit 130, and
// leave no temporary file behind; a signal while a study's variants are read
// stops it too; a study too large to hold is refused before any work; an
// output that is a FIFO or a symbolic link is written through, not replaced.
#include "support.hpp"

#include <chrono>
#include <fstream>
#include <set>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>

extern char** environ;

namespace {

/// A child process running the cornering binary, its stderr to a file.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& stderr_path) {
    std::vector<std::string> words{CORNERING_CLI};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int error = posix_spawn(&pid_, CORNERING_CLI, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) throw std::runtime_error(std::string("posix_spawn failed: ") + std::strerror(error));
  }
  ~Child() {
    if (pid_ > 0) {  // a test that failed half-way: never leave the process behind
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  /// Waits (at most 120 s) until the child handles `sig` (SigCgt of /proc):
  /// on a loaded machine a fixed sleep can end before the handlers are in
  /// place, and the signal then kills the child instead.
  void wait_until_it_catches(int sig) const {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    for (;;) {
      std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
      std::string line;
      while (std::getline(in, line)) {
        if (line.rfind("SigCgt:", 0) == 0 && ((std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1u)) return;
      }
      REQUIRE(std::chrono::steady_clock::now() < until);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  /// The exit status, or nullopt if the child is still running after `timeout`.
  std::optional<int> wait(std::chrono::duration<double> timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        pid_ = -1;
        return status;
      }
      if (std::chrono::steady_clock::now() > until) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

 private:
  pid_t pid_ = -1;
};

/// A temporary output file: the hidden ".NAME.RANDOM.tmp" of a file system
/// without O_TMPFILE (or the "NAME.tmp.PID.N" of earlier versions).
bool has_temporary_file(const std::filesystem::path& folder) {
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) return true;
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("an interrupted sweep writes every point solved so far and exits 130", "[interrupt]") {
  for (const int sig : {SIGTERM, SIGINT}) {
    CAPTURE(sig);
    test::TempDir dir;
    const std::string csv_path = dir.file("curves.csv");
    const std::string err_path = dir.file("stderr.txt");
    // 5 speeds x 400 masses x 10 roll stiffnesses: 20000 curves, far more than
    // a fraction of a second solves on any build.
    Child child({"sweep", "--speed", "10,15,20,25,30", "--vary", "body.mass=1000:1500:400", "--vary",
                 "rear_axle.roll_stiffness=20000:40000:10", "--jobs", "1", "-o", csv_path},
                err_path);
    // A study reports no line per curve: wait for the signal handlers, then
    // long enough for some variants (a few ms each) to be solved.
    child.wait_until_it_catches(sig);
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    child.signal(sig);
    const std::optional<int> status = child.wait(std::chrono::seconds(60));
    REQUIRE(status.has_value());  // it stops within a curve point, not at the end of the study
    const std::string err = test::read_file(err_path);
    CAPTURE(err.size() > 2000 ? err.substr(err.size() - 2000) : err);
    REQUIRE(WIFEXITED(*status));
    CHECK(WEXITSTATUS(*status) == 130);
    CHECK(err.find("interrupted; every point solved so far was written") != std::string::npos);

    // The CSV: the sweep's header plus the varied keys, whole rows only.
    REQUIRE(std::filesystem::exists(csv_path));
    const std::string text = test::read_file(csv_path);
    REQUIRE_FALSE(text.empty());
    CHECK(text.back() == '\n');
    const test::Csv csv = test::parse_csv(text);
    const std::vector<std::string> header =
        cornering::curve_table().names({"body.mass", "rear_axle.roll_stiffness"});
    CHECK(csv.header == header);
    REQUIRE(csv.rows.size() > 0);
    const int point = csv.column("point");
    const int curve = csv.column("curve");
    const std::set<std::string> kinds = {"start", "regular", "fold", "end", "stability", "stick", "slip"};  // (no brake/drive at ax = 0)
    int last_curve = -1;
    for (std::size_t i = 0; i < csv.rows.size(); ++i) {
      const std::vector<std::string>& row = csv.rows[i];
      CAPTURE(i);
      REQUIRE(row.size() == header.size());
      CHECK(kinds.count(row[point]) == 1);
      const int id = std::stoi(row[curve]);
      if (id != last_curve) {  // curves in order, each from its start point
        CHECK(id == last_curve + 1);
        CHECK(row[point] == "start");
        last_curve = id;
      }
      for (std::size_t k = 0; k < row.size(); ++k) {
        if (header[k] == "manoeuvre" || header[k] == "point" || header[k] == "understeer_gradient" ||
            header[k] == "wn" || header[k] == "zeta" || header[k] == "eig_max_re" || header[k] == "clutch" ||
            header[k] == "tyre_limit" || header[k] == "regime" || header[k] == "vehicle" || header[k] == "differential" || header[k] == "tyre") {
          continue;  // text, or empty where not defined
        }
        CAPTURE(header[k], row[k]);
        std::size_t used = 0;
        const double x = std::stod(row[k], &used);
        CHECK(used == row[k].size());
        CHECK(std::isfinite(x));
      }
    }
    CHECK(last_curve >= 0);
    CHECK(last_curve < 19999);  // cut short
    CHECK_FALSE(has_temporary_file(dir.path()));
  }
}

TEST_CASE("a signal while a study's variants are read stops it with 130", "[interrupt]") {
  test::TempDir dir;
  const std::string csv_path = dir.file("rows.csv");
  const std::string err_path = dir.file("stderr.txt");
  // 1000 x 1000 variants: each a copy of the car with two keys applied and validated,
  // about 3 s in all (Release; more under the sanitizers), so 0.5 s lands while reading.
  Child child({"solve", "--speed", "20", "--ay", "1", "--vary", "body.mass=1000:2000:1000", "--vary",
               "body.yaw_inertia=1000:2000:1000", "-o", csv_path},
              err_path);
  child.wait_until_it_catches(SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  child.signal(SIGTERM);
  const std::optional<int> status = child.wait(std::chrono::seconds(60));
  REQUIRE(status.has_value());
  const std::string err = test::read_file(err_path);
  CAPTURE(err);
  REQUIRE(WIFEXITED(*status));
  CHECK(WEXITSTATUS(*status) == 130);
  CHECK(err == "cornering: interrupted while reading the variants; nothing was solved\n");
  CHECK_FALSE(std::filesystem::exists(csv_path));
  CHECK_FALSE(has_temporary_file(dir.path()));
}

TEST_CASE("a study with more variants than can be held is refused before any work", "[interrupt]") {
  const test::CliResult r = test::run_cli({"sweep", "--speed", "20", "--vary", "body.mass=1000:2000:100000", "--vary",
                                           "body.yaw_inertia=1000:2000:100000"});
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(r.err == "cornering: --vary: the study would have 100000 x 100000 = 1e+10 variants; at most 1000000 are "
                 "allowed\n");
}

TEST_CASE("an output that is a FIFO or a symbolic link is written through, not replaced", "[interrupt][output]") {
  test::TempDir dir;
  const test::CliResult expected = test::run_cli({"coeffs"});
  REQUIRE(expected.exit_code == 0);
  // A FIFO (as /dev/null or /dev/stdout would be: not a regular file) is
  // opened and written, never renamed over.
  const std::string fifo = dir.file("fifo");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // The read end is open first (non-blocking), so the CLI's open and its ~1 KB
  // of output never wait; what it wrote is then read back.
  const int read_end = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  REQUIRE(read_end >= 0);
  const test::CliResult r = test::run_cli({"coeffs", "-o", fifo});
  std::string received;
  char buffer[4096];
  for (ssize_t n; (n = ::read(read_end, buffer, sizeof buffer)) > 0;) received.append(buffer, static_cast<std::size_t>(n));
  ::close(read_end);
  CHECK(r.exit_code == 0);
  CHECK(received == expected.out);
  CHECK(std::filesystem::is_fifo(std::filesystem::symlink_status(fifo)));
  // A symbolic link stays a link; its target gets the output.
  const std::string target = dir.write("target.csv", "old\n");
  const std::string link = dir.file("link.csv");
  std::filesystem::create_symlink("target.csv", link);
  CHECK(test::run_cli({"coeffs", "-o", link}).exit_code == 0);
  CHECK(std::filesystem::is_symlink(std::filesystem::symlink_status(link)));
  CHECK(test::read_file(target) == expected.out);
  CHECK_FALSE(has_temporary_file(dir.path()));
}
