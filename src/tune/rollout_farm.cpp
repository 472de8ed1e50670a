// The rollout farm (rollout_farm.hpp): rank 0's requests, the workers' service, the wire format.
//
// Wire: every request is one Broadcast from rank 0, its first byte the operation:
//   kDone     int32 status
//   kChannel  uint64 id, LoopSetup, uint64 n, Disturbance x n           (a context)
//   kVehicle  uint64 id, VehicleSetup, uint64 n, VehicleParameters x n,
//             uint64 m, VehicleScenario x m                             (a context)
//   kDrop     uint64 id                                                 (forget a context)
//   kLanes    uint64 id, int32 threads, uint64 g, gain sets, uint64 L, lanes x L
//   kCheck    uint64 n, path (n bytes), uint64 m, text hash (m bytes)
// Structs travel as their bytes (static_assert: trivially copyable); every rank runs the same
// executable (checked at the start, main.cpp), so their layout is the same. A gain set is
// delta1, delta2, K, L, uint64 q + 1, Gamma (a vehicle's: its four channels in order).
// kLanes answers with one Gather: each rank's Reply, then its block's metrics (sizes known to
// every rank); kCheck with one GatherAny: "" or why the rank's file differs.

#include "dobtc/rollout_farm.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <new>
#include <stdexcept>
#include <type_traits>

#include "dobtc/cluster.hpp"
#include "dobtc/errors.hpp"

namespace dobtc {
namespace {

enum Op : unsigned char { kDone = 1, kChannel, kVehicle, kDrop, kLanes, kCheck };

static_assert(std::is_trivially_copyable_v<LoopSetup>);
static_assert(std::is_trivially_copyable_v<Disturbance>);
static_assert(std::is_trivially_copyable_v<BatchLane>);
static_assert(std::is_trivially_copyable_v<Metrics>);
static_assert(std::is_trivially_copyable_v<VehicleSetup>);
static_assert(std::is_trivially_copyable_v<VehicleParameters>);
static_assert(std::is_trivially_copyable_v<VehicleScenario>);
static_assert(std::is_trivially_copyable_v<VehicleLane>);
static_assert(std::is_trivially_copyable_v<VehicleMetrics>);

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class Writer {
 public:
  template <typename T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <typename T>
  void PutAll(const std::vector<T>& v) {
    Put<std::uint64_t>(v.size());
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void PutText(const std::string& s) {
    Put<std::uint64_t>(s.size());
    out_ += s;
  }
  void PutGains(const Gains& g) {
    Put(g.delta1);
    Put(g.delta2);
    Put(g.K);
    Put(g.L);
    PutAll(g.Gamma);
  }
  std::string& Text() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  template <typename T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <typename T>
  std::vector<T> GetAll() {
    const std::uint64_t n = Get<std::uint64_t>();
    if (n > (in_.size() - at_) / std::max<std::size_t>(1, sizeof(T)))
      throw std::logic_error("rollout farm: a request shorter than its count");
    std::vector<T> v(static_cast<std::size_t>(n));
    if (n) std::memcpy(v.data(), in_.data() + at_, v.size() * sizeof(T));
    at_ += v.size() * sizeof(T);
    return v;
  }
  std::string GetText() {
    const std::uint64_t n = Get<std::uint64_t>();
    Need(static_cast<std::size_t>(n));
    std::string s = in_.substr(at_, static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    return s;
  }
  Gains GetGains() {
    Gains g;
    g.delta1 = Get<double>();
    g.delta2 = Get<double>();
    g.K = Get<double>();
    g.L = Get<double>();
    g.Gamma = GetAll<double>();
    return g;
  }

 private:
  void Need(std::size_t n) const {
    if (in_.size() - at_ < n) throw std::logic_error("rollout farm: a truncated request");
  }
  const std::string& in_;
  std::size_t at_ = 0;
};

/// What a rank's part of a kLanes answer starts with.
struct Reply {
  std::int32_t status = 0;  ///< 0 fine, else the error's kind (Fault)
  std::int32_t length = 0;  ///< of message
  double simulate_seconds = 0;
  char message[240] = {};
};
enum Fault : std::int32_t { kFine = 0, kInvalidArgument, kOutOfMemory, kOther };

/// Runs `simulate` and says how it went (nothing escapes: the ranks must all reach the Gather).
template <typename F>
Reply Attempt(const F& simulate) {
  Reply r;
  auto fail = [&r](Fault f, const char* what) {
    r.status = f;
    const std::size_t n = std::min(std::strlen(what), sizeof r.message - 1);
    std::memcpy(r.message, what, n);
    r.length = static_cast<std::int32_t>(n);
  };
  const double t0 = Now();
  try {
    simulate();
  } catch (const std::invalid_argument& e) {
    fail(kInvalidArgument, e.what());
  } catch (const std::bad_alloc&) {
    fail(kOutOfMemory, "out of memory");
  } catch (const std::exception& e) {
    fail(kOther, e.what());
  } catch (...) {
    fail(kOther, "unknown exception");
  }
  r.simulate_seconds = Now() - t0;
  return r;
}

[[noreturn]] void Rethrow(const Reply& r, int rank) {
  const std::string what(r.message, static_cast<std::size_t>(r.length));
  switch (r.status) {
    case kInvalidArgument: throw std::invalid_argument(what);
    case kOutOfMemory: throw std::bad_alloc();
    default:
      throw std::runtime_error(rank == 0 ? what : "on rank " + std::to_string(rank) + ": " + what);
  }
}

FarmStats& Stats() {
  static FarmStats s;
  return s;
}

/// Rank 0's state: the next context id, whether the workers still serve.
struct Service {
  std::uint64_t next_id = 1;
  bool ended = false;
};
Service& TheService() {
  static Service s;
  return s;
}

bool Farming() { return cluster::Distributed() && cluster::Root() && !TheService().ended; }

/// Sends a context to the workers; forgets it there when the last copy of the farm goes.
struct Registration {
  std::uint64_t id = 0;
  ~Registration() {
    if (id == 0 || !Farming()) return;
    try {
      Writer w;
      w.Put<unsigned char>(kDrop);
      w.Put(id);
      cluster::Broadcast(&w.Text());
    } catch (...) {  // a lost rank: the run is ending anyway
    }
  }
};

std::shared_ptr<Registration> Register(Writer& w) {
  auto reg = std::make_shared<Registration>();
  if (!Farming()) return reg;
  reg->id = TheService().next_id++;
  // The id goes right after the operation byte (the writer holds op, then the id's place).
  std::memcpy(&w.Text()[1], &reg->id, sizeof reg->id);
  cluster::Broadcast(&w.Text());
  return reg;
}

/// The lanes request's common part, the rank's block simulated by `simulate(first, last)`, the
/// Gather, the rethrow of the first error, and the stats: every farm's Run.
template <typename M, typename Sim>
std::vector<M> Distribute(std::string request, std::size_t lanes, const Sim& simulate) {
  FarmStats& stats = Stats();
  const double t0 = Now();
  ++stats.batches;
  stats.lanes += static_cast<long long>(lanes);
  if (!Farming()) {
    std::vector<M> out;
    const Reply r = Attempt([&] { out = simulate(std::size_t{0}, lanes); });
    const double t = Now() - t0;
    stats.wall_seconds += t;
    stats.simulate_seconds += r.simulate_seconds;
    stats.own_simulate_seconds += r.simulate_seconds;
    if (r.status != kFine) Rethrow(r, 0);
    return out;
  }
  const cluster::Traffic before = cluster::Counters();
  cluster::Broadcast(&request);
  const int N = cluster::Size();
  std::size_t first = 0, last = 0;
  LaneBlock(lanes, 0, N, &first, &last);
  std::vector<M> mine;
  const Reply own = Attempt([&] { mine = simulate(first, last); });
  std::string part(reinterpret_cast<const char*>(&own), sizeof own);
  if (own.status == kFine)
    part.append(reinterpret_cast<const char*>(mine.data()), mine.size() * sizeof(M));
  else
    part.append((last - first) * sizeof(M), '\0');
  std::vector<std::size_t> counts;
  for (int r = 0; r < N; ++r) {
    LaneBlock(lanes, r, N, &first, &last);
    counts.push_back(sizeof(Reply) + (last - first) * sizeof(M));
  }
  const std::string all = cluster::Gather(part, counts);
  std::vector<M> out(lanes);
  std::size_t at = 0;
  double slowest = 0;
  const Reply* failed = nullptr;
  int failed_rank = 0;
  for (int r = 0; r < N; ++r) {
    LaneBlock(lanes, r, N, &first, &last);
    const Reply* reply = reinterpret_cast<const Reply*>(all.data() + at);
    Reply head;
    std::memcpy(&head, reply, sizeof head);
    slowest = std::max(slowest, head.simulate_seconds);
    if (head.status != kFine && !failed) {
      failed = reply;
      failed_rank = r;
    }
    if (last > first)
      std::memcpy(static_cast<void*>(out.data() + first), all.data() + at + sizeof(Reply),
                  (last - first) * sizeof(M));
    at += counts[static_cast<std::size_t>(r)];
  }
  const cluster::Traffic after = cluster::Counters();
  stats.bytes += (after.bytes_sent - before.bytes_sent) + (after.bytes_received - before.bytes_received);
  stats.wall_seconds += Now() - t0;
  stats.simulate_seconds += slowest;
  stats.own_simulate_seconds += own.simulate_seconds;
  if (failed) {
    Reply head;
    std::memcpy(&head, failed, sizeof head);
    Rethrow(head, failed_rank);
  }
  return out;
}

}  // namespace

std::vector<BatchLane> BatchLanes(std::size_t gains, std::size_t disturbances,
                                  const std::vector<std::uint64_t>& noise_keys) {
  std::vector<BatchLane> lanes;
  lanes.reserve(gains * disturbances * noise_keys.size());
  for (std::size_t g = 0; g < gains; ++g)
    for (std::size_t s = 0; s < disturbances; ++s)
      for (const std::uint64_t key : noise_keys)
        lanes.push_back({static_cast<int>(g), static_cast<int>(s), key});
  return lanes;
}

void LaneBlock(std::size_t lanes, int rank, int ranks, std::size_t* first, std::size_t* last) {
  // floor(r L / N) without overflow: with L = q N + m, r L / N = r q + r m / N, and r m < N^2.
  const auto at = [lanes, ranks](int r) {
    const std::size_t n = static_cast<std::size_t>(ranks), k = static_cast<std::size_t>(r);
    return (lanes / n) * k + (lanes % n) * k / n;
  };
  *first = at(rank);
  *last = at(rank + 1);
}

FarmStats GetFarmStats() { return Stats(); }

namespace {

/// A batch's request to the other ranks (empty when not farming): kLanes, the registration's
/// id, the threads, the gain sets (each written by `put`) and the lanes.
template <typename G, typename Lane, typename Put>
std::string LaneRequest(const Registration& registration, int threads, const std::vector<G>& gains,
                        const std::vector<Lane>& lanes, Put put) {
  if (!Farming()) return {};
  Writer w;
  w.Put<unsigned char>(kLanes);
  w.Put(registration.id);
  w.Put<std::int32_t>(threads);
  w.Put<std::uint64_t>(gains.size());
  for (const G& g : gains) put(w, g);
  w.PutAll(lanes);
  return std::move(w.Text());
}

}  // namespace

// ---- channel -----------------------------------------------------------------------------------

struct ChannelFarm::Data {
  LoopSetup setup;
  std::vector<Disturbance> disturbances;
  std::shared_ptr<Registration> registration;
};

ChannelFarm::ChannelFarm(const LoopSetup& setup, const std::vector<Disturbance>& disturbances,
                         int threads)
    : threads_(std::max(1, threads)) {
  auto d = std::make_shared<Data>();
  d->setup = setup;
  d->disturbances = disturbances;
  Writer w;
  w.Put<unsigned char>(kChannel);
  w.Put<std::uint64_t>(0);  // the id (Register)
  w.Put(setup);
  w.PutAll(disturbances);
  d->registration = Register(w);
  data_ = std::move(d);
}

std::vector<Metrics> ChannelFarm::Run(const std::vector<Gains>& gains,
                                      const std::vector<BatchLane>& lanes) const {
  const Data& d = *data_;
  std::string request = LaneRequest(*d.registration, threads_, gains, lanes,
                                    [](Writer& w, const Gains& g) { w.PutGains(g); });
  return Distribute<Metrics>(std::move(request), lanes.size(), [&](std::size_t a, std::size_t b) {
    const std::vector<BatchLane> block(lanes.begin() + static_cast<long>(a),
                                       lanes.begin() + static_cast<long>(b));
    return SimulateLanes(d.setup, gains, d.disturbances, block, BatchOptions{threads_, false});
  });
}

// ---- vehicle -----------------------------------------------------------------------------------

struct VehicleFarm::Data {
  VehicleSetup setup;
  std::vector<VehicleParameters> plants;
  std::vector<VehicleScenario> scenarios;
  std::shared_ptr<Registration> registration;
};

VehicleFarm::VehicleFarm(const VehicleSetup& setup, const std::vector<VehicleParameters>& plants,
                         const std::vector<VehicleScenario>& scenarios, int threads)
    : threads_(std::max(1, threads)) {
  auto d = std::make_shared<Data>();
  d->setup = setup;
  d->plants = plants;
  d->scenarios = scenarios;
  Writer w;
  w.Put<unsigned char>(kVehicle);
  w.Put<std::uint64_t>(0);
  w.Put(setup);
  w.PutAll(plants);
  w.PutAll(scenarios);
  d->registration = Register(w);
  data_ = std::move(d);
}

VehicleFarm::VehicleFarm(const VehicleCase& problem, int threads)
    : VehicleFarm(problem.setup, problem.plants, problem.scenarios, threads) {}

std::vector<VehicleMetrics> VehicleFarm::Run(const std::vector<VehicleGains>& gains,
                                             const std::vector<VehicleLane>& lanes) const {
  const Data& d = *data_;
  std::string request = LaneRequest(*d.registration, threads_, gains, lanes,
                                    [](Writer& w, const VehicleGains& g) {
                                      for (const Gains& c : g.channel) w.PutGains(c);
                                    });
  return Distribute<VehicleMetrics>(
      std::move(request), lanes.size(), [&](std::size_t a, std::size_t b) {
        const std::vector<VehicleLane> block(lanes.begin() + static_cast<long>(a),
                                             lanes.begin() + static_cast<long>(b));
        return SimulateVehicleLanes(d.setup, d.plants, gains, d.scenarios, block,
                                    BatchOptions{threads_, false});
      });
}

VehicleLaneRunner VehicleFarm::Runner() const {
  return [this](const std::vector<VehicleGains>& gains, const std::vector<VehicleLane>& lanes) {
    return Run(gains, lanes);
  };
}

// ---- the service -------------------------------------------------------------------------------

void CheckSameFileOnEveryRank(const std::string& path, const std::string& text) {
  if (!Farming()) return;
  Writer w;
  w.Put<unsigned char>(kCheck);
  w.PutText(path);
  w.PutText(cluster::Fnv1a(text));
  cluster::Broadcast(&w.Text());
  const std::vector<std::string> answers = cluster::GatherAny("");
  for (std::size_t r = 1; r < answers.size(); ++r)
    if (!answers[r].empty())
      throw InputError(path, 0, "",
                       cluster::Describe(static_cast<int>(r)) + " " + answers[r] +
                           ": every rank must read the same problem file");
}

namespace {

/// A worker's answer to kCheck: "" if its file at `path` has the text hash `hash`.
std::string CheckFile(const std::string& path, const std::string& hash) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open it";
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string mine = cluster::Fnv1a(text);
  if (mine != hash) return "reads other text there (fnv1a " + mine + ", rank 0's " + hash + ")";
  return "";
}

struct WorkerContext {
  bool vehicle = false;
  LoopSetup setup{};
  std::vector<Disturbance> disturbances;
  VehicleSetup vsetup{};
  std::vector<VehicleParameters> plants;
  std::vector<VehicleScenario> scenarios;
};

template <typename M>
void Answer(const Reply& r, const std::vector<M>& metrics, std::size_t lanes, int ranks) {
  std::string part(reinterpret_cast<const char*>(&r), sizeof r);
  std::size_t first = 0, last = 0;
  if (r.status == kFine)
    part.append(reinterpret_cast<const char*>(metrics.data()), metrics.size() * sizeof(M));
  std::vector<std::size_t> counts;
  for (int q = 0; q < ranks; ++q) {
    LaneBlock(lanes, q, ranks, &first, &last);
    counts.push_back(sizeof(Reply) + (last - first) * sizeof(M));
  }
  if (r.status != kFine) part.resize(counts[static_cast<std::size_t>(cluster::Rank())], '\0');
  cluster::Gather(part, counts);
}

}  // namespace

int ServeRolloutRequests() {
  std::map<std::uint64_t, WorkerContext> contexts;
  const int me = cluster::Rank(), N = cluster::Size();
  for (;;) {
    std::string request;
    cluster::Broadcast(&request);
    Reader in(request);
    const unsigned char op = in.Get<unsigned char>();
    switch (op) {
      case kDone: return in.Get<std::int32_t>();
      case kChannel: {
        const std::uint64_t id = in.Get<std::uint64_t>();
        WorkerContext c;
        c.setup = in.Get<LoopSetup>();
        c.disturbances = in.GetAll<Disturbance>();
        contexts[id] = std::move(c);
        break;
      }
      case kVehicle: {
        const std::uint64_t id = in.Get<std::uint64_t>();
        WorkerContext c;
        c.vehicle = true;
        c.vsetup = in.Get<VehicleSetup>();
        c.plants = in.GetAll<VehicleParameters>();
        c.scenarios = in.GetAll<VehicleScenario>();
        contexts[id] = std::move(c);
        break;
      }
      case kDrop: contexts.erase(in.Get<std::uint64_t>()); break;
      case kCheck: {
        const std::string path = in.GetText();
        const std::string hash = in.GetText();
        cluster::GatherAny(CheckFile(path, hash));
        break;
      }
      case kLanes: {
        const std::uint64_t id = in.Get<std::uint64_t>();
        const int threads = in.Get<std::int32_t>();
        const auto it = contexts.find(id);
        if (it == contexts.end()) throw std::logic_error("rollout farm: an unknown context");
        const WorkerContext& c = it->second;
        const std::uint64_t g = in.Get<std::uint64_t>();
        if (!c.vehicle) {
          std::vector<Gains> gains;
          for (std::uint64_t i = 0; i < g; ++i) gains.push_back(in.GetGains());
          const std::vector<BatchLane> lanes = in.GetAll<BatchLane>();
          std::size_t first = 0, last = 0;
          LaneBlock(lanes.size(), me, N, &first, &last);
          std::vector<Metrics> m;
          const Reply r = Attempt([&] {
            const std::vector<BatchLane> block(lanes.begin() + static_cast<long>(first),
                                               lanes.begin() + static_cast<long>(last));
            m = SimulateLanes(c.setup, gains, c.disturbances, block, BatchOptions{threads, false});
          });
          Answer(r, m, lanes.size(), N);
        } else {
          std::vector<VehicleGains> gains(static_cast<std::size_t>(g));
          for (VehicleGains& v : gains)
            for (Gains& ch : v.channel) ch = in.GetGains();
          const std::vector<VehicleLane> lanes = in.GetAll<VehicleLane>();
          std::size_t first = 0, last = 0;
          LaneBlock(lanes.size(), me, N, &first, &last);
          std::vector<VehicleMetrics> m;
          const Reply r = Attempt([&] {
            const std::vector<VehicleLane> block(lanes.begin() + static_cast<long>(first),
                                                 lanes.begin() + static_cast<long>(last));
            m = SimulateVehicleLanes(c.vsetup, c.plants, gains, c.scenarios, block,
                                     BatchOptions{threads, false});
          });
          Answer(r, m, lanes.size(), N);
        }
        break;
      }
      default: throw std::logic_error("rollout farm: an unknown request");
    }
  }
}

void EndRolloutService(int status) {
  if (!Farming()) return;
  Writer w;
  w.Put<unsigned char>(kDone);
  w.Put<std::int32_t>(status);
  cluster::Broadcast(&w.Text());
  TheService().ended = true;
}

}  // namespace dobtc
