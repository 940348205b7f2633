#include "ga/mpi_evaluator.h"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/error.h"
#include "core/hash.h"
#include "core/world_spec.h"

namespace formica::ga {

namespace {

// Message tags.
constexpr int kTagTask = 1;    // rank 0 -> worker: one task
constexpr int kTagStop = 2;    // rank 0 -> worker: no more tasks, ever
constexpr int kTagResult = 3;  // worker -> rank 0: a task's result
constexpr int kTagError = 4;   // worker -> rank 0: a task could not be run; why
constexpr int kTagWorld = 5;   // rank 0 -> worker: a world to load (before any task in it)
constexpr int kTagWorldOk = 6; // worker -> rank 0: the world loaded and its hash matches

// What a kTagError message's first byte says.
constexpr std::uint8_t kErrorEvaluation = 0;  // the evaluation threw
constexpr std::uint8_t kErrorWorld = 1;       // the worker could not load the world (reply to kTagWorld)

void Check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// Bytes in, bytes out; numbers in the machine's own representation (every
// rank of a job runs the same binary on the same kind of machine).
class Writer {
 public:
  template <typename T>
  void Put(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void PutString(const std::string& s) {
    Put<std::uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  std::vector<char> Take() { return std::move(bytes_); }

 private:
  std::vector<char> bytes_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& b) : b_(b) {}
  template <typename T>
  T Get() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string GetString() {
    const auto n = Get<std::uint64_t>();
    Need(n);
    std::string s(b_.data() + at_, n);
    at_ += n;
    return s;
  }
  /// A count of items that follow, each at least `item_bytes` long: refused if
  /// they could not fit in the rest of the message.
  std::uint64_t GetCount(std::uint64_t item_bytes) {
    const auto n = Get<std::uint64_t>();
    if (n > (b_.size() - at_) / item_bytes) throw std::runtime_error("MPI message: truncated");
    return n;
  }
  void End() const {
    if (at_ != b_.size()) throw std::runtime_error("MPI message: trailing bytes");
  }

 private:
  void Need(std::uint64_t n) const {
    if (n > b_.size() - at_) throw std::runtime_error("MPI message: truncated");
  }
  const std::vector<char>& b_;
  std::size_t at_ = 0;
};

// Waits for a message without spinning a core: MPI's blocking receive polls
// flat out, which on an oversubscribed machine takes time from the ranks
// evaluating. The sleep backs off from 20 us to `cap`.
MPI_Status WaitForMessage(int source, std::chrono::microseconds cap) {
  std::chrono::microseconds nap(20);
  for (;;) {
    int flag = 0;
    MPI_Status st;
    Check(MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
    if (flag) return st;
    std::this_thread::sleep_for(nap);
    nap = std::min(nap * 2, cap);
  }
}

std::vector<char> Receive(const MPI_Status& st) {
  int n = 0;
  Check(MPI_Get_count(&st, MPI_BYTE, &n), "MPI_Get_count");
  std::vector<char> bytes(static_cast<std::size_t>(n));
  Check(MPI_Recv(bytes.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  return bytes;
}

// Rank 0 out of step with the workers (a malformed or unexpected message):
// results may still be on their way, so no orderly end is possible.
[[noreturn]] void EndJob(const std::exception& e) {
  std::cerr << "formica: " << e.what() << "; ending the MPI job\n";
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::_Exit(1);  // MPI_Abort does not return
}

void Send(const std::vector<char>& bytes, int dest, int tag) {
  Check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD), "MPI_Send");
}

}  // namespace

// ---------------------------------------------------------------------------
// Wire form
// ---------------------------------------------------------------------------

std::vector<char> EncodeTask(std::uint64_t id, std::uint64_t world, const Genome& genome,
                             const EvaluationSeeds& seeds) {
  Writer w;
  w.Put(id);
  w.Put(world);
  w.Put(seeds.layout);
  w.Put(seeds.behaviour);
  w.Put<std::uint64_t>(genome.values.size());
  for (double v : genome.values) w.Put(v);
  return w.Take();
}

void DecodeTask(const std::vector<char>& bytes, std::uint64_t& id, std::uint64_t& world, Genome& genome,
                EvaluationSeeds& seeds) {
  Reader r(bytes);
  id = r.Get<std::uint64_t>();
  world = r.Get<std::uint64_t>();
  seeds.layout = r.Get<std::uint64_t>();
  seeds.behaviour = r.Get<std::uint64_t>();
  genome.values.resize(r.GetCount(sizeof(double)));
  for (double& v : genome.values) v = r.Get<double>();
  r.End();
}

std::vector<char> EncodeResult(std::uint64_t id, const EvaluationResult& result) {
  Writer w;
  w.Put(id);
  w.Put<std::int64_t>(result.collected);
  w.Put<std::uint8_t>(result.ok ? 1 : 0);
  w.PutString(result.failure);
  w.Put<std::uint64_t>(result.metrics.size());
  for (const ResultMetrics::Ref m : result.metrics) {
    w.PutString(m.name);
    w.Put(m.value);
  }
  return w.Take();
}

EvaluationResult DecodeResult(const std::vector<char>& bytes, std::uint64_t& id) {
  Reader r(bytes);
  EvaluationResult result;
  id = r.Get<std::uint64_t>();
  result.collected = static_cast<int>(r.Get<std::int64_t>());
  result.ok = r.Get<std::uint8_t>() != 0;
  result.failure = r.GetString();
  Metrics metrics(r.GetCount(sizeof(std::uint64_t) + sizeof(double)));  // name length, value
  for (Metric& m : metrics) {
    m.name = r.GetString();
    m.value = r.Get<double>();
  }
  result.metrics = metrics;
  r.End();
  return result;
}

std::vector<char> EncodeWorld(const WorldSpec& world) {
  Writer w;
  w.Put(world.hash);
  w.PutString(world.file);
  w.Put<std::uint64_t>(world.overrides.size());
  for (const ConfigOverride& o : world.overrides) {
    w.PutString(o.path);
    w.PutString(o.value);
  }
  return w.Take();
}

WorldRef DecodeWorld(const std::vector<char>& bytes) {
  Reader r(bytes);
  WorldRef ref;
  ref.hash = r.Get<std::uint64_t>();
  ref.file = r.GetString();
  ref.overrides.resize(r.GetCount(2 * sizeof(std::uint64_t)));  // two string lengths
  for (ConfigOverride& o : ref.overrides) {
    o.path = r.GetString();
    o.value = r.GetString();
  }
  r.End();
  return ref;
}

// ---------------------------------------------------------------------------
// Session
// ---------------------------------------------------------------------------

MpiSession::MpiSession() {
  int provided = MPI_THREAD_SINGLE;
  Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  threads_ok_ = provided >= MPI_THREAD_FUNNELED;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::Abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; this keeps the promise if it did
}

// ---------------------------------------------------------------------------
// Rank 0
// ---------------------------------------------------------------------------

MpiEvaluator::MpiEvaluator(const MpiSession& session)
    : size_(session.size()),
      local_(session.threads_ok_ || session.size() == 1),
      known_(static_cast<std::size_t>(session.size())) {
  if (session.rank() != 0) throw std::logic_error("MpiEvaluator lives on rank 0");
}

MpiEvaluator::~MpiEvaluator() {
  for (int r = 1; r < size_; ++r) MPI_Send(nullptr, 0, MPI_BYTE, r, kTagStop, MPI_COMM_WORLD);
}

void MpiEvaluator::ShareWorld(const WorldSpec& world) {
  std::vector<int> sent;
  for (int r = 1; r < size_; ++r) {
    const std::vector<std::uint64_t>& known = known_[r];
    if (std::find(known.begin(), known.end(), world.hash) != known.end()) continue;
    Send(EncodeWorld(world), r, kTagWorld);
    sent.push_back(r);
  }
  // Every answer, then the first (lowest) rank's refusal: nothing of this
  // world has run anywhere yet, so a refusal leaves no results behind.
  std::string refusal;
  try {
    for (const int r : sent) {
      const MPI_Status st = WaitForMessage(r, std::chrono::microseconds(2000));
      const std::vector<char> bytes = Receive(st);
      if (st.MPI_TAG == kTagWorldOk) {
        known_[r].push_back(world.hash);
        continue;
      }
      if (st.MPI_TAG != kTagError || bytes.empty() || bytes[0] != static_cast<char>(kErrorWorld))
        throw std::runtime_error("MPI: unexpected answer to a world (tag " + std::to_string(st.MPI_TAG) + ")");
      if (refusal.empty()) refusal = "rank " + std::to_string(r) + ": " + std::string(bytes.begin() + 1, bytes.end());
    }
  } catch (const std::exception& e) {
    EndJob(e);
  }
  if (!refusal.empty()) throw ConfigError(world.file, "world", refusal);
}

std::vector<EvaluationResult> MpiEvaluator::EvaluateAll(const WorldSpec& world, const std::vector<Genome>& genomes,
                                                        const std::vector<EvaluationTask>& tasks) {
  if (world.file.empty()) throw std::logic_error("MpiEvaluator: a world not loaded from a file cannot be sent");
  const std::size_t n = tasks.size();
  std::vector<EvaluationResult> results(n);
  if (n == 0) return results;
  ShareWorld(world);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};

  // Rank 0's own share, on a thread that makes no MPI call.
  std::exception_ptr local_error;
  std::thread local;
  if (local_) {
    local = std::thread([&] {
      try {
        while (!stop) {
          const std::size_t i = next.fetch_add(1);
          if (i >= n) break;
          results[i] = Evaluate(world, genomes[tasks[i].genome], tasks[i].seeds);
        }
      } catch (...) {
        local_error = std::current_exception();
        stop = true;
      }
    });
  }

  // Tasks in flight per worker: one, or two where evaluations are short (the
  // grid's take a millisecond), so that a worker computes its next task while
  // its last result travels and rank 0 gets round to answering. Long ones
  // (physics) go one at a time: a queued task could make the others wait.
  std::vector<int> in_flight(static_cast<std::size_t>(size_), 0);
  int outstanding = 0;
  auto top_up = [&](int rank, int depth) {
    while (!stop && in_flight[rank] < depth) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      Send(EncodeTask(i, world.hash, genomes[tasks[i].genome], tasks[i].seeds), rank, kTagTask);
      ++in_flight[rank], ++outstanding;
    }
  };
  std::string worker_error;
  std::size_t received = 0;
  const auto start = std::chrono::steady_clock::now();
  try {
    for (int r = 1; r < size_; ++r) top_up(r, 1);
    while (outstanding > 0) {
      // How long an evaluation takes, as seen so far (each rank does about 1/size of them).
      const auto per_task = (std::chrono::steady_clock::now() - start) * size_ / std::max<std::size_t>(received, 1);
      // Poll about 50 times per evaluation, between 20 us (grid) and 2 ms
      // (physics), so that waiting costs the evaluation thread beside it next to nothing.
      const auto cap = std::clamp(std::chrono::duration_cast<std::chrono::microseconds>(per_task / 50),
                                  std::chrono::microseconds(20), std::chrono::microseconds(2000));
      const MPI_Status st = WaitForMessage(MPI_ANY_SOURCE, cap);
      const std::vector<char> bytes = Receive(st);
      ++received, --outstanding, --in_flight[st.MPI_SOURCE];
      if (st.MPI_TAG == kTagError) {
        if (bytes.empty()) throw std::runtime_error("MPI: an empty error message");
        if (worker_error.empty()) {
          worker_error = "rank " + std::to_string(st.MPI_SOURCE) + ": " + std::string(bytes.begin() + 1, bytes.end());
        }
        stop = true;
        continue;
      }
      if (st.MPI_TAG != kTagResult) throw std::runtime_error("MPI: unexpected message tag " + std::to_string(st.MPI_TAG));
      std::uint64_t id = 0;
      EvaluationResult r = DecodeResult(bytes, id);
      if (id >= n) throw std::runtime_error("MPI: a result for task " + std::to_string(id) + " of " + std::to_string(n));
      results[id] = std::move(r);
      top_up(st.MPI_SOURCE, per_task < std::chrono::milliseconds(20) ? 2 : 1);
    }
  } catch (const std::exception& e) {
    EndJob(e);
  }
  if (local.joinable()) local.join();
  if (local_error) std::rethrow_exception(local_error);
  if (!worker_error.empty()) throw std::runtime_error("evaluation failed on " + worker_error);
  if (!local_ && next.load() < n) throw std::logic_error("MpiEvaluator: tasks left over");
  return results;
}

// ---------------------------------------------------------------------------
// Workers
// ---------------------------------------------------------------------------

void RunMpiWorker(const Registry& registry, const std::string& plugin_error) {
  std::vector<WorldSpec> worlds;  // those loaded and confirmed to rank 0
  for (;;) {
    const MPI_Status st = WaitForMessage(0, std::chrono::microseconds(1000));
    const std::vector<char> bytes = Receive(st);
    if (st.MPI_TAG == kTagStop) return;
    if (st.MPI_TAG == kTagWorld) {
      const WorldRef ref = DecodeWorld(bytes);
      std::string error;
      if (!plugin_error.empty()) {
        error = "cannot load a plug-in: " + plugin_error;  // nothing runs on this rank
      } else {
        try {
          WorldSpec world = LoadWorldFile(ref.file, ref.overrides, registry);
          if (world.hash == ref.hash) {
            worlds.push_back(std::move(world));
            Send({}, 0, kTagWorldOk);
            continue;
          }
          error = ref.file + ": this rank's copy differs from rank 0's (hash " + Hex64(world.hash) +
                  ", rank 0 has " + Hex64(ref.hash) + "): every rank must see the same files";
        } catch (const std::exception& e) {
          error = e.what();
        }
      }
      std::vector<char> reply(1, static_cast<char>(kErrorWorld));
      reply.insert(reply.end(), error.begin(), error.end());
      Send(reply, 0, kTagError);
      continue;
    }
    if (st.MPI_TAG != kTagTask) throw std::runtime_error("MPI: unexpected message tag " + std::to_string(st.MPI_TAG));
    std::uint64_t id = 0, hash = 0;
    Genome genome;
    EvaluationSeeds seeds;
    DecodeTask(bytes, id, hash, genome, seeds);
    const auto it = std::find_if(worlds.begin(), worlds.end(), [&](const WorldSpec& w) { return w.hash == hash; });
    if (it == worlds.end()) throw std::runtime_error("MPI: a task for a world this rank has not loaded");
    std::vector<char> reply;
    int tag = kTagResult;
    try {
      reply = EncodeResult(id, Evaluate(*it, genome, seeds));
    } catch (const std::exception& e) {
      const std::string why = e.what();
      reply.assign(1, static_cast<char>(kErrorEvaluation));
      reply.insert(reply.end(), why.begin(), why.end());
      tag = kTagError;
    }
    Send(reply, 0, tag);
  }
}

}  // namespace formica::ga
