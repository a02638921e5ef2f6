#include "fingerbench/bench/sweep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "fingerbench/bench/progress.hpp"

namespace fingerbench::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string describe(const PlannedTrial& t) {
  std::string s =
      "trial " + std::to_string(t.index) + " (" + t.id + ", seed " + std::to_string(t.request.seed);
  for (const auto& [key, value] : t.request.overrides) s += ", " + key + "=" + value;
  return s + ")";
}

// The stop's counterfactual, on the worker thread; a failure is a result too (stored as a note).
StopRecord evaluate(const StopEvaluator& evaluator, const sim::StopQualityOptions& options,
                    const sim::TrialRequest& request, const sim::TrialResult& result) {
  StopRecord record;
  record.rule = stop_rule(options);
  const auto start = Clock::now();
  try {
    record.quality = evaluator(request, result, options);
  } catch (const std::exception& e) {
    record.quality = {};
    record.error = std::string("the counterfactual threw: ") + e.what();
  }
  record.wall_s = seconds_since(start);
  return record;
}

// The queue between the workers and the writer.
struct Handoff {
  std::mutex mutex;
  std::condition_variable ready_or_idle;
  std::vector<TrialRecord> ready;
  int running_workers = 0;
  std::exception_ptr error;
  std::string error_trial;
};

class WorkerPool {
 public:
  WorkerPool(const std::vector<const PlannedTrial*>& pending, const TrialFunction& trial,
             Handoff& handoff, const RunOptions& options, int jobs)
      : pending_(pending),
        trial_(trial),
        handoff_(handoff),
        cancel_(options.cancel),
        stop_on_error_(options.stop_on_error),
        stop_evaluator_(options.stop_evaluator),
        stop_options_(options.stop_options) {
    handoff_.running_workers = jobs;
    for (int i = 0; i < jobs; ++i) threads_.emplace_back([this] { work(); });
  }
  ~WorkerPool() {
    stop();
    for (auto& t : threads_) t.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  void stop() { stop_.store(true); }
  bool stopped() const { return stop_.load(); }

 private:
  bool cancelled() const { return stop_.load() || (cancel_ != nullptr && cancel_->load()); }

  void work() {
    while (!cancelled()) {
      const std::size_t i = next_.fetch_add(1);
      if (i >= pending_.size()) break;
      try {
        const sim::TrialRequest& request = pending_[i]->request;
        TrialRecord record{pending_[i], trial_(request), {}, std::nullopt};
        if (stop_evaluator_ && sim::is_stop(record.result.outcome))
          record.stop = evaluate(stop_evaluator_, stop_options_, request, record.result);
        hand_off(std::move(record));
      } catch (const std::exception& e) {
        if (!stop_on_error_) {
          hand_off(TrialRecord{pending_[i], {}, e.what(), std::nullopt});
          continue;
        }
        fail(i);
        break;
      } catch (...) {
        fail(i);
        break;
      }
    }
    const std::lock_guard lock(handoff_.mutex);
    --handoff_.running_workers;
    handoff_.ready_or_idle.notify_one();
  }

  void hand_off(TrialRecord&& record) {
    const std::lock_guard lock(handoff_.mutex);
    handoff_.ready.push_back(std::move(record));
    handoff_.ready_or_idle.notify_one();
  }
  // Keeps the first failure (inside a catch block) and stops every worker.
  void fail(std::size_t i) {
    const std::lock_guard lock(handoff_.mutex);
    if (!handoff_.error) {
      handoff_.error = std::current_exception();
      handoff_.error_trial = describe(*pending_[i]);
    }
    stop_.store(true);
  }

  const std::vector<const PlannedTrial*>& pending_;
  const TrialFunction& trial_;
  Handoff& handoff_;
  const std::atomic<bool>* cancel_;
  bool stop_on_error_;
  const StopEvaluator& stop_evaluator_;
  sim::StopQualityOptions stop_options_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

}  // namespace

std::string stop_rule(const sim::StopQualityOptions& options) {
  char tolerance[32];
  std::snprintf(tolerance, sizeof tolerance, "%g", options.slip_tolerance_mm);
  return std::string("dropped") + (options.contact_break_justifies ? ", " : " or ") + "slip > " +
         tolerance + " mm" + (options.contact_break_justifies ? " or a new contact break" : "");
}

RunStats run_trials(const SweepPlan& plan, const TrialFunction& trial, ResultsStore& store,
                    std::int64_t experiment_id, const RunOptions& options) {
  if (options.jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
  const auto start = Clock::now();
  RunStats stats;
  const auto stored = store.stored_trial_ids();
  std::vector<const PlannedTrial*> pending;
  for (const auto& t : plan.trials) {
    if (!in_shard(t, options.shard)) continue;
    ++stats.in_shard;
    if (stored.count(t.id) > 0) {
      ++stats.already_stored;
    } else {
      pending.push_back(&t);
    }
  }
  std::optional<ProgressReporter> progress;
  if (options.progress != nullptr) {
    progress.emplace(*options.progress, options.live_progress, pending.size(),
                     stats.already_stored);
  }

  Handoff handoff;
  {
    const int jobs = static_cast<int>(std::min<std::size_t>(
        static_cast<std::size_t>(options.jobs), std::max<std::size_t>(pending.size(), 1)));
    WorkerPool pool(pending, trial, handoff, options, jobs);
    for (;;) {
      std::vector<TrialRecord> batch;
      bool workers_done = false;
      {
        std::unique_lock lock(handoff.mutex);
        handoff.ready_or_idle.wait_for(lock, std::chrono::milliseconds(250), [&] {
          return !handoff.ready.empty() || handoff.running_workers == 0;
        });
        batch.swap(handoff.ready);
        workers_done = handoff.running_workers == 0;
      }
      if (!batch.empty()) {
        const auto write_start = Clock::now();
        try {
          store.write_trials(experiment_id, batch);
        } catch (...) {
          pool.stop();  // the pool's destructor waits for the running trials
          throw;
        }
        stats.db_write_s += seconds_since(write_start);
        stats.ran += batch.size();
        for (const auto& r : batch) {
          stats.trial_wall_s += r.result.wall_time_s;
          if (r.stop) {
            stats.counterfactual_wall_s += r.stop->wall_s;
            stats.stops_evaluated += r.stop->quality.evaluated ? 1 : 0;
          }
          if (r.error.empty()) continue;
          if (stats.errors++ == 0) stats.first_error = describe(*r.planned) + ": " + r.error;
        }
      }
      if (progress) progress->update(stats.ran, seconds_since(start));
      if (workers_done) break;
    }
  }
  stats.wall_s = seconds_since(start);
  if (progress) progress->finish(stats.ran, stats.wall_s);
  if (handoff.error) {
    try {
      std::rethrow_exception(handoff.error);
    } catch (const std::exception& e) {
      throw std::runtime_error(handoff.error_trial + ": " + e.what());
    }
  }
  stats.interrupted = stats.ran + stats.already_stored < stats.in_shard;
  return stats;
}

SweepJobResult execute_sweep(const SweepJob& job, const TrialFunction& trial,
                             const RequestValidator& validate) {
  // Everything is validated before the database is touched.
  if (job.run.jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
  const auto loaded = load_sweep(job.sweep_file, job.sets, validate);
  const auto identity = identity_of(loaded.plan, job.fake_trials);
  const bool resuming = job.resume && std::filesystem::exists(job.out);
  auto store =
      resuming ? ResultsStore::resume(job.out, identity) : ResultsStore::create(job.out, identity);
  if (resuming) {
    store.close_abandoned_experiments();
    store.delete_error_trials();
  }

  ExperimentRecord record;
  record.sweep_file = job.sweep_file.string();
  record.sweep_text = loaded.text;
  record.shard = job.run.shard;
  record.jobs = job.run.jobs;
  record.fake_trials = job.fake_trials;
  record.provenance = collect_provenance();
  SweepJobResult result;
  if (resuming) result.provenance_differences = store.provenance_differences(record.provenance);
  if (job.run.progress != nullptr) {
    for (const std::string& d : result.provenance_differences)
      *job.run.progress << "sweep: warning: resuming trials made with another " << d
                        << "; results are bit-identical only on one code revision and CPU kind\n";
  }
  const auto experiment = store.begin_experiment(record);

  RunOptions run = job.run;
  if (!job.stop_quality || !loaded.spec.stop_quality) run.stop_evaluator = {};
  run.stop_options = loaded.spec.stop_quality_options;
  result.plan_trials = loaded.plan.trials.size();
  try {
    result.stats = run_trials(loaded.plan, trial, store, experiment, run);
  } catch (...) {
    store.end_experiment(experiment, "failed");
    throw;
  }
  result.status = result.stats.interrupted ? "interrupted" : "completed";
  store.end_experiment(experiment, result.status);
  return result;
}

}  // namespace fingerbench::bench
