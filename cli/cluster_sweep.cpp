#include "cli/cluster_sweep.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "api/json_text.hpp"
#include "api/run_request_json.hpp"
#include "api/version.hpp"
#include "db/open_store.hpp"

namespace eelab::cli {

namespace {

// A word for a shell command line: in single quotes, with ' written as '\''.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string self_path() {
  std::array<char, 4096> buf{};
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  return n > 0 ? std::string(buf.data(), static_cast<std::size_t>(n)) : std::string("eelab");
}

// Runs `argv` (no shell), returns its exit status and stdout.
int run_program(const std::vector<std::string>& argv, std::string& out) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    dup2(fds[1], 1);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(fds[1]);
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int run_cluster_sweep(const sweep::SweepSpec& spec, const std::vector<sweep::Point>& points,
                      const ClusterSweepOptions& o) {
  std::unique_ptr<db::Store> store;
  try {
    if (!db::is_postgres_url(o.db))
      throw db::OpenError(db::OpenError::Reason::unsupported, o.db, "a sweep on workers needs --db postgresql://…");
    store = db::open_store(o.db);
  } catch (const db::StoreError& e) {
    std::cerr << "eelab sweep: cannot use the database \"" << db::redacted_url(o.db) << "\": " << e.what() << "\n";
    return 1;
  }
  std::size_t valid = 0;
  for (const auto& p : points) valid += p.spec.has_value();
  db::NewSweep ns;
  ns.spec_json = api::dump_json_text(sweep::sweep_spec_json(spec));
  ns.total = static_cast<std::int64_t>(valid);
  ns.status = db::SweepState::running;
  const db::SweepRecord sw = store->create_sweep(ns);
  std::vector<std::future<db::RunRecord>> pending;
  for (const auto& p : points) {
    if (!p.spec) continue;  // invalid points: refused before (--invalid fail), or left out here
    db::NewRun nr;
    const nlohmann::json normalized = api::normalized_request(*p.spec);
    nr.request_json = api::dump_json_text(normalized);
    nr.normalized_request_json = nr.request_json;
    nr.request_hash = p.hash;
    nr.version = api::version_string();
    nr.sweep_id = sw.id;
    nr.for_workers = true;
    pending.push_back(store->submit_run(std::move(nr)));
  }
  for (auto& f : pending) f.get();
  std::cout << sw.id << std::endl;  // the first line: the sweep's id
  std::cerr << "eelab sweep: sweep " << sw.id << ": " << valid << " point(s) queued in " << store->describe() << "\n";

  if (o.slurm_tasks > 0) {
    const std::string worker = quoted(self_path()) + " worker --db " + quoted(o.db) + " --jobs 1 --exit-when-idle " +
                               std::to_string(o.worker_idle_s);
    std::vector<std::string> argv = {"sbatch",         "--parsable", "--job-name",
                                     "eelab-" + sw.id, "--array",    "0-" + std::to_string(o.slurm_tasks - 1)};
    for (const auto& a : o.sbatch_args) argv.push_back(a);
    argv.push_back("--wrap");
    argv.push_back(worker);
    std::string out;
    const int rc = run_program(argv, out);
    if (rc != 0) {
      std::cerr << "eelab sweep: sbatch failed (exit " << rc << "): " << out << "\n";
      return 1;
    }
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    std::cerr << "eelab sweep: Slurm job array " << out << " (" << o.slurm_tasks << " tasks of eelab worker)\n";
  }
  if (!o.wait) return 0;

  for (;;) {
    const auto now = store->get_sweep(sw.id);
    if (!now) {
      std::cerr << "eelab sweep: sweep " << sw.id << " is gone\n";
      return 1;
    }
    if (now->status != db::SweepState::queued && now->status != db::SweepState::running) {
      db::RunQuery q;
      q.sweep_id = sw.id;
      q.status = "completed";
      q.limit = 1;
      const std::int64_t completed = store->list_runs(q).total;
      std::cout << "sweep " << sw.id << " " << db::to_string(now->status) << ": " << now->done << " of " << now->total
                << " points ended, " << completed << " completed, " << now->failed << " failed" << std::endl;
      return completed == now->total ? 0 : 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

}  // namespace eelab::cli
