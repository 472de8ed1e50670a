// The dobtc Python module (issue 20): `import dobtc`, on the api layer's ProblemApi alone.
//
//   p = dobtc.load("problems/vehicle/hover-turn.toml")
//   p.kind, p.name, p.path, p.baseline, p.scenarios
//   p.simulate(gains=None, trajectory=False, scenario=0, plant=0, noise=0, stride=1, threads=2)
//   p.check(gains=None, threads=2)
//   p.evaluate(gains=(None,), threads=2)
//   p.tune(budget=3000, seed=1, threads=2, algorithm="pipeline", time_limit=0, holdout=None,
//          out=None, gains_from=[], progress=None)
//   p.pareto(metric="tv_per_s", points=8, budget=3000, seed=1, threads=2, holdout=None,
//            out=None, progress=None)
//
// Results are the CLI's JSON as Python objects (dicts keep the CLI's key order; JSON's null,
// which the CLI writes for a non-finite number, is None). Bad input raises ValueError with the
// CLI's one-line message (file:line: key: what). Every argument is converted and checked here,
// whether or not the call uses it, so a wrong type is that one line too, naming the keyword and
// what was given ("budget: must be an integer in 1..1000000000, got 1e+308 (float)"), never
// pybind11's TypeError listing the signature: integers are Python ints or anything with
// __index__ (numpy integers), not bools and not floats (3000.0 neither); numbers of seconds are
// ints or floats; paths are str or os.PathLike; flags are True or False. The ranges the
// problem decides (a scenario's index, pareto's least budget for its points, holdout with no
// draws) are the library's to check, with its messages.
//
// The work runs on a worker thread with the GIL released; the calling thread wakes every
// kPollSeconds to run Python's signal handlers (PyErr_CheckSignals) and, for tune and pareto,
// to hand the library's newest progress report to progress= (a dict, at most every
// kProgressSeconds, and the last report when the run ends). Ctrl-C during tune or pareto sets
// the search's stop flag and the call returns the best point so far ("interrupted": true,
// "signal": "SIGINT (Ctrl-C)"), as the CLI does; during simulate or check, KeyboardInterrupt is
// raised once the rollouts end. An exception from progress= stops the search the same way and
// is raised once the library returns (the result is dropped; with out= the stopped run's files
// are written, their "signal" naming the exception).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dobtc/errors.hpp"
#include "dobtc/holdout.hpp"
#include "dobtc/pareto.hpp"
#include "dobtc/problem_api.hpp"
#include "dobtc/tuner.hpp"

namespace py = pybind11;

namespace dobtc::python {
namespace {

/// How often the waiting thread takes the GIL to run Python's signal handlers [s]: short
/// enough for Ctrl-C to feel immediate, long enough to cost nothing.
constexpr double kPollSeconds = 0.05;
/// The least time between two calls of progress= [s] (the library reports about as often).
constexpr double kProgressSeconds = 0.25;

py::object ToPython(const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::ordered_json::value_t::null:
      return py::none();
    case nlohmann::ordered_json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::ordered_json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::ordered_json::value_t::number_float: {
      const double x = j.get<double>();
      if (!std::isfinite(x)) return py::none();  // what the CLI's JSON holds there
      return py::float_(x);
    }
    case nlohmann::ordered_json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::ordered_json::value_t::array: {
      py::list out;
      for (const auto& e : j) out.append(ToPython(e));
      return std::move(out);
    }
    case nlohmann::ordered_json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = ToPython(it.value());
      return std::move(out);
    }
    default:
      return py::none();
  }
}


// ---- Arguments: each converted and checked, a bad one an InputError naming its keyword ------

/// A given argument for an error message: its repr (about 60 characters at most) and type.
std::string Describe(const py::handle& o) {
  std::string r;
  try {
    r = py::repr(o).cast<std::string>();
  } catch (const std::exception&) {  // a __repr__ that raises, an int too long to print
    r = "?";
  }
  constexpr std::size_t kMaxRepr = 60;
  if (r.size() > kMaxRepr) {
    std::size_t n = kMaxRepr - 3;
    while (n > 0 && (static_cast<unsigned char>(r[n]) & 0xC0) == 0x80) --n;  // whole UTF-8
    r = r.substr(0, n) + "...";
  }
  return r + " (" + Py_TYPE(o.ptr())->tp_name + ")";
}

[[noreturn]] void BadArgument(const std::string& key, const std::string& what,
                              const py::handle& got) {
  throw InputError(key, 0, "", what + ", got " + Describe(got));
}

bool IsBool(const py::handle& o) {
  if (PyBool_Check(o.ptr())) return true;
  const std::string type = Py_TYPE(o.ptr())->tp_name;
  return type == "numpy.bool_" || type == "numpy.bool";
}

/// An integer in lo..hi: a Python int or anything with __index__ (numpy's integers); not a
/// bool (an int to Python, a flag to the reader) and not a float, integral or not.
template <typename Int>
Int Integer(const py::handle& o, const std::string& key, Int lo, Int hi,
            const std::string& what) {
  static_assert(std::is_integral_v<Int> && sizeof(Int) <= sizeof(long long));
  if (IsBool(o)) BadArgument(key, what, o);
  PyObject* index = PyNumber_Index(o.ptr());
  if (index == nullptr) {
    PyErr_Clear();
    BadArgument(key, what, o);
  }
  const py::object i = py::reinterpret_steal<py::object>(index);
  if constexpr (std::is_signed_v<Int>) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
    if (overflow == 0 && v >= lo && v <= hi) return static_cast<Int>(v);
  } else {
    const unsigned long long v = PyLong_AsUnsignedLongLong(i.ptr());  // < 0: OverflowError
    if (PyErr_Occurred() != nullptr) {
      PyErr_Clear();
    } else if (v >= lo && v <= hi) {
      return static_cast<Int>(v);
    }
  }
  BadArgument(key, what, o);
}

/// A number of seconds: an int or a float (numpy's too), finite and >= 0 (the CLI's words).
double Seconds(const py::handle& o, const std::string& key) {
  const std::string what = "must be a finite number of seconds >= 0";
  const PyNumberMethods* nb = Py_TYPE(o.ptr())->tp_as_number;
  if (IsBool(o) || nb == nullptr || (nb->nb_float == nullptr && nb->nb_index == nullptr))
    BadArgument(key, what, o);
  const double x = PyFloat_AsDouble(o.ptr());
  if (x == -1.0 && PyErr_Occurred() != nullptr) {
    PyErr_Clear();
    BadArgument(key, what, o);
  }
  if (!std::isfinite(x) || x < 0) BadArgument(key, what, o);
  return x;
}

/// A str as UTF-8 (the bytes pybind11's std::string would give), or nothing if `o` is none.
std::optional<std::string> Utf8(const py::handle& o) {
  if (!PyUnicode_Check(o.ptr())) return std::nullopt;
  Py_ssize_t size = 0;
  const char* s = PyUnicode_AsUTF8AndSize(o.ptr(), &size);
  if (s == nullptr) {  // lone surrogates
    PyErr_Clear();
    return std::nullopt;
  }
  return std::string(s, static_cast<std::size_t>(size));
}

std::string Text(const py::handle& o, const std::string& key, const std::string& what) {
  std::optional<std::string> s = Utf8(o);
  if (!s) BadArgument(key, what, o);
  return std::move(*s);
}

/// A path: a str or os.PathLike (pathlib.Path) giving a str; not bytes.
std::optional<std::string> PathOf(const py::handle& o) {
  PyObject* p = PyOS_FSPath(o.ptr());
  if (p == nullptr) {
    PyErr_Clear();
    return std::nullopt;
  }
  return Utf8(py::reinterpret_steal<py::object>(p));
}

std::string PathArg(const py::handle& o, const std::string& key, const std::string& what) {
  std::optional<std::string> s = PathOf(o);
  if (!s) BadArgument(key, what, o);
  return std::move(*s);
}

/// An out= argument: None (no files, "") or a directory, not empty.
std::string OutDir(const py::handle& o, const std::string& key) {
  if (o.is_none()) return "";
  const std::string dir = PathArg(o, key, "must be None or a directory (str or os.PathLike)");
  if (dir.empty()) BadArgument(key, "must not be empty", o);
  return dir;
}

/// gains_from=: a list or tuple of paths, none empty (None: none).
std::vector<std::string> PathList(const py::handle& o, const std::string& key) {
  std::vector<std::string> out;
  if (o.is_none()) return out;
  const std::string what = "must be a list of paths (str or os.PathLike, not empty)";
  if (!PyList_Check(o.ptr()) && !PyTuple_Check(o.ptr())) BadArgument(key, what, o);
  for (const py::handle e : py::reinterpret_borrow<py::sequence>(o)) {
    std::optional<std::string> path = PathOf(e);
    if (!path || path->empty()) BadArgument(key, what, o);
    out.push_back(std::move(*path));
  }
  return out;
}

bool Flag(const py::handle& o, const std::string& key) {
  if (!IsBool(o)) BadArgument(key, "must be True or False", o);
  return PyObject_IsTrue(o.ptr()) == 1;
}

/// holdout=: None (the CLI's default, -1) or a number of draws.
int Holdout(const py::handle& o) {
  if (o.is_none()) return -1;
  return Integer<int>(o, "holdout", 0, kMaxHoldoutDraws,
                      "must be None or an integer in 0.." + std::to_string(kMaxHoldoutDraws));
}

int Threads(const py::handle& o) {
  return Integer<int>(o, "threads", 1, 256, "must be an integer in 1..256");
}

/// An index the problem bounds (scenario, plant, noise): its range is the library's to check.
long Index(const py::handle& o, const std::string& key) {
  return Integer<long>(o, key, 0, LONG_MAX, "must be an integer >= 0");
}

/// progress=: None or a callable.
py::object Callback(const py::handle& o, const std::string& key) {
  if (!o.is_none() && PyCallable_Check(o.ptr()) == 0)
    BadArgument(key, "must be None or a callable (given a dict of the progress)", o);
  return py::reinterpret_borrow<py::object>(o);
}

/// A gains value (the --gains JSON form as dicts, lists and numbers) as JSON; `where` names it
/// ("gains", "gains.roll.K").
nlohmann::json FromPython(const py::handle& o, const std::string& where) {
  const std::string what = "must be a number, list or dict (the --gains JSON form)";
  if (o.is_none()) return nullptr;
  if (PyBool_Check(o.ptr())) return o.ptr() == Py_True;
  if (PyLong_Check(o.ptr())) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(o.ptr(), &overflow);
    if (overflow == 0) return v;
    const double x = PyLong_AsDouble(o.ptr());  // as the --gains JSON parser reads it
    if (x == -1.0 && PyErr_Occurred() != nullptr) {
      PyErr_Clear();
      BadArgument(where, what, o);
    }
    return x;
  }
  if (std::optional<std::string> s = Utf8(o)) return std::move(*s);
  if (PyDict_Check(o.ptr())) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& kv : py::reinterpret_borrow<py::dict>(o)) {
      std::optional<std::string> key = Utf8(kv.first);
      if (!key) BadArgument(where, "keys must be strings", kv.first);
      out[*key] = FromPython(kv.second, where + "." + *key);
    }
    return out;
  }
  if (PyUnicode_Check(o.ptr()) || PyBytes_Check(o.ptr()) || PyByteArray_Check(o.ptr()))
    BadArgument(where, what, o);
  if (PySequence_Check(o.ptr())) {  // lists, tuples, numpy arrays
    nlohmann::json out = nlohmann::json::array();
    for (const py::handle e : py::reinterpret_borrow<py::sequence>(o))
      out.push_back(FromPython(e, where));
    return out;
  }
  // numpy scalars and other numbers
  const PyNumberMethods* nb = Py_TYPE(o.ptr())->tp_as_number;
  if (nb != nullptr && nb->nb_float != nullptr) {
    const double x = PyFloat_AsDouble(o.ptr());
    if (x == -1.0 && PyErr_Occurred() != nullptr) {
      PyErr_Clear();
      BadArgument(where, what, o);
    }
    return x;
  }
  BadArgument(where, what, o);
}

/// A gains= argument: None (the problem's own) or a dict.
nlohmann::json Gains(const py::handle& o) {
  if (!o.is_none() && !PyDict_Check(o.ptr()))
    BadArgument("gains", "must be None or a dict of gains (the --gains JSON form)", o);
  return FromPython(o, "gains");
}

/// The arguments tune and pareto share, converted and checked (each naming its keyword).
struct SearchArgs {
  SearchArgs(const py::handle& budget_arg, const py::handle& seed_arg,
             const py::handle& threads_arg, const py::handle& holdout_arg,
             const py::handle& out_arg, const py::handle& progress_arg)
      : budget(Integer<long>(budget_arg, "budget", 1, kMaxBudget,
                             "must be an integer in 1.." + std::to_string(kMaxBudget))),
        seed(Integer<std::uint64_t>(seed_arg, "seed", 0, UINT64_MAX,
                                    "must be an integer in 0..2^64-1")),
        threads(Threads(threads_arg)),
        holdout(Holdout(holdout_arg)),
        out(OutDir(out_arg, "out")),
        progress(Callback(progress_arg, "progress")) {}

  /// Into ProblemTuneOptions or ProblemParetoOptions.
  template <typename Options>
  void Into(Options& o) const {
    o.budget = budget;
    o.seed = seed;
    o.threads = threads;
    o.holdout = holdout;
    o.out = out;
  }

  long budget;
  std::uint64_t seed;
  int threads;
  int holdout;
  std::string out;
  py::object progress;  ///< None or a callable
};

// ---- Running the work ------------------------------------------------------------------------

/// The stop flag of one call and the stop's name (Ctrl-C's, or the progress callback's).
class Interrupt {
 public:
  /// The first call names the stop; the name is written before the flag is set, and the
  /// library reads it only once it sees the flag.
  void Stop(std::string why) {
    if (flag_.load()) return;
    reason_ = std::move(why);
    flag_.store(true);
  }
  StopCheck Check() {
    StopCheck c;
    c.flag = &flag_;
    c.reason = [this] { return reason_; };
    return c;
  }

 private:
  std::atomic<bool> flag_{false};
  std::string reason_ = "SIGINT (Ctrl-C)";  // the CLI's word for it
};

py::object Finite(double x) { return std::isfinite(x) ? py::object(py::float_(x)) : py::none(); }

py::dict ProgressDict(const TuneProgress& p) {
  py::dict d;
  d["evaluations"] = p.evaluations;
  d["budget"] = p.budget;
  d["elapsed"] = p.elapsed;
  d["best_cost"] = Finite(p.best_cost);  // None until a feasible point
  d["stage"] = p.stage;
  return d;
}

py::dict ProgressDict(const ParetoProgress& p) {
  py::dict d;
  d["rung"] = p.rung;
  d["rungs"] = p.rungs;
  d["rung_name"] = p.rung_name;
  d["evaluations"] = p.evaluations;
  d["budget"] = p.budget;
  d["elapsed"] = p.elapsed;
  d["tune"] = ProgressDict(p.tune);
  return d;
}

/// The library's progress reports (made on its threads, without the GIL) for a Python callable
/// on the calling thread: Post keeps the newest; Deliver (GIL held) calls the callable with it
/// if it is new and kProgressSeconds have passed since the last call, or at once if `last`.
template <typename Progress>
class ProgressRelay {
 public:
  explicit ProgressRelay(py::object callback) : callback_(std::move(callback)) {}
  bool Active() const { return !callback_.is_none(); }

  void Post(const Progress& p) {
    std::lock_guard<std::mutex> lock(mu_);
    latest_ = p;
    ++posted_;
  }

  void Deliver(bool last) {
    const auto now = std::chrono::steady_clock::now();
    if (!last && called_ && now - last_call_ < std::chrono::duration<double>(kProgressSeconds))
      return;
    Progress p;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (posted_ == delivered_) return;
      delivered_ = posted_;
      p = latest_;
    }
    called_ = true;
    last_call_ = now;
    callback_(ProgressDict(p));
  }

 private:
  py::object callback_;
  std::mutex mu_;
  Progress latest_;
  unsigned long posted_ = 0, delivered_ = 0;
  bool called_ = false;
  std::chrono::steady_clock::time_point last_call_;
};

/// What stopped a search: a KeyboardInterrupt is Ctrl-C, anything else the progress callback's.
std::string StopName(const py::error_already_set& e) {
  if (e.matches(PyExc_KeyboardInterrupt)) return "SIGINT (Ctrl-C)";
  std::string type = "an exception";
  try {
    type = py::str(e.type().attr("__name__")).cast<std::string>();
  } catch (const std::exception&) {
  }
  return "an exception in the progress callback (" + type + ")";
}

/// Runs `work` on a worker thread with the GIL released; every kPollSeconds the calling thread
/// runs Python's signal handlers and `on_wake(false)` (if given). A handler's exception
/// (KeyboardInterrupt) or on_wake's stops `interrupt` (when given) and is raised after the work
/// ends, unless it is a KeyboardInterrupt and `swallow_interrupt` (the work returned its own
/// interrupted result). The work's exception is rethrown here. Once the work has ended well and
/// nothing stopped it, on_wake(true) runs (its exception is raised).
template <typename T>
T RunInterruptible(const std::function<T()>& work, Interrupt* interrupt, bool swallow_interrupt,
                   const std::function<void(bool)>& on_wake = nullptr) {
  std::packaged_task<T()> task(work);
  std::future<T> done = task.get_future();
  std::optional<py::error_already_set> pending;
  {
    py::gil_scoped_release release;
    std::thread worker(std::move(task));
    const auto period = std::chrono::duration<double>(kPollSeconds);
    while (done.wait_for(period) != std::future_status::ready) {
      if (pending) continue;
      py::gil_scoped_acquire acquire;
      // Nothing may leave this loop by an exception: the worker is still running.
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (on_wake) on_wake(false);
      } catch (py::error_already_set& e) {
        pending.emplace(std::move(e));
      } catch (const std::exception& e) {
        PyErr_SetString(PyExc_RuntimeError, e.what());
        pending.emplace();
      }
      if (pending && interrupt) interrupt->Stop(StopName(*pending));
    }
    worker.join();
  }
  if (pending && !(swallow_interrupt && pending->matches(PyExc_KeyboardInterrupt)))
    throw std::move(*pending);
  T result = done.get();
  if (!pending && on_wake) on_wake(true);
  return result;
}

/// tune or pareto: the shared arguments into `o`, the stop flag, progress= relayed, `run(o)`
/// on the worker thread; the result as Python objects.
template <typename Progress, typename Options, typename Run>
py::object RunSearch(Options& o, const SearchArgs& a, const Run& run) {
  a.Into(o);
  Interrupt interrupt;
  o.stop = interrupt.Check();
  ProgressRelay<Progress> relay(a.progress);
  std::function<void(bool)> on_wake;
  if (relay.Active()) {
    o.progress = [&relay](const Progress& p) { relay.Post(p); };
    on_wake = [&relay](bool last) { relay.Deliver(last); };
  }
  return ToPython(RunInterruptible<nlohmann::ordered_json>([&] { return run(o); }, &interrupt,
                                                           true, on_wake));
}

py::dict TrajectoryArrays(const Trajectory& t) {
  py::dict out;
  for (const TrajectoryColumn& c : t.columns) {
    std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(t.rows)};
    if (c.width > 1) shape.push_back(static_cast<py::ssize_t>(c.width));
    py::array_t<double> a(shape);
    std::copy(c.values.begin(), c.values.end(), a.mutable_data());
    out[py::str(c.name)] = std::move(a);
  }
  return out;
}

class PyProblem {
 public:
  explicit PyProblem(const std::string& path) : p_(OpenProblem(path)) {}
  /// load(path) and Problem(path): a str or os.PathLike.
  static PyProblem Load(const py::handle& path) {
    return PyProblem(PathArg(path, "path", "must be a problem file's path (str or os.PathLike)"));
  }

  std::string Kind() const { return p_->Kind(); }
  std::string Name() const { return p_->Name(); }
  std::string Path() const { return p_->Path(); }
  py::object Baseline() const { return ToPython(p_->BaselineJson()); }
  py::object Scenarios() const { return ToPython(p_->ScenariosJson()); }

  py::object Simulate(const py::object& gains_arg, const py::object& trajectory_arg,
                      const py::object& scenario, const py::object& plant,
                      const py::object& noise, const py::object& stride,
                      const py::object& threads_arg) const {
    const nlohmann::json g = Gains(gains_arg);
    const bool trajectory = Flag(trajectory_arg, "trajectory");
    const TrajectoryRequest which{Index(scenario, "scenario"), Index(plant, "plant"),
                                  Index(noise, "noise"),
                                  Integer<long>(stride, "stride", 1, LONG_MAX,
                                                "must be an integer >= 1")};
    const int threads = Threads(threads_arg);
    const ProblemApi& p = *p_;
    using Result = std::pair<nlohmann::ordered_json, std::optional<Trajectory>>;
    Result r = RunInterruptible<Result>(
        [&]() -> Result {
          std::optional<Trajectory> traj;
          if (trajectory) traj = p.Record(g, which);
          return {p.Simulate(g, threads), std::move(traj)};
        },
        nullptr, false);
    py::object out = ToPython(r.first);
    if (r.second) out["trajectory"] = TrajectoryArrays(*r.second);
    return out;
  }

  py::object Check(const py::object& gains_arg, const py::object& threads_arg) const {
    const nlohmann::json g = Gains(gains_arg);
    const int threads = Threads(threads_arg);
    const ProblemApi& p = *p_;
    return ToPython(RunInterruptible<nlohmann::ordered_json>(
        [&] { return p.Check(g, threads); }, nullptr, false));
  }

  py::object Evaluate(const py::object& gains_arg, const py::object& threads_arg) const {
    const std::string what = "must be a list of gain sets (each None or a dict), 1.." +
                             std::to_string(kMaxEvaluateBatch) + " of them";
    if (!PyList_Check(gains_arg.ptr()) && !PyTuple_Check(gains_arg.ptr()))
      BadArgument("gains", what, gains_arg);
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(gains_arg);
    if (seq.size() < 1 || seq.size() > kMaxEvaluateBatch) BadArgument("gains", what, gains_arg);
    std::vector<nlohmann::json> g;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const py::object e = seq[i];
      const std::string key = "gains[" + std::to_string(i) + "]";
      if (!e.is_none() && !PyDict_Check(e.ptr()))
        BadArgument(key, "must be None or a dict of gains (the --gains JSON form)", e);
      g.push_back(FromPython(e, key));
    }
    const int threads = Threads(threads_arg);
    const ProblemApi& p = *p_;
    return ToPython(RunInterruptible<nlohmann::ordered_json>(
        [&] { return p.Evaluate(g, threads); }, nullptr, false));
  }

  py::object Tune(const py::object& budget, const py::object& seed, const py::object& threads,
                  const py::object& algorithm, const py::object& time_limit,
                  const py::object& holdout, const py::object& out,
                  const py::object& gains_from, const py::object& progress) const {
    const SearchArgs a(budget, seed, threads, holdout, out, progress);
    ProblemTuneOptions o;
    o.algorithm = Text(algorithm, "algorithm", "must be a string (one of " + AlgorithmNames() + ")");
    o.time_limit = Seconds(time_limit, "time_limit");
    o.gains_from = PathList(gains_from, "gains_from");
    const ProblemApi& p = *p_;
    return RunSearch<TuneProgress>(o, a, [&p](const ProblemTuneOptions& x) { return p.Tune(x); });
  }

  py::object Pareto(const py::object& metric, const py::object& points, const py::object& budget,
                    const py::object& seed, const py::object& threads, const py::object& holdout,
                    const py::object& out, const py::object& progress) const {
    ProblemParetoOptions o;
    o.metric = Text(metric, "metric", "must be a string (a metric's name)");
    o.points = Integer<int>(points, "points", 1, kMaxParetoPoints,
                            "must be an integer in 1.." + std::to_string(kMaxParetoPoints));
    const SearchArgs a(budget, seed, threads, holdout, out, progress);
    const ProblemApi& p = *p_;
    return RunSearch<ParetoProgress>(o, a,
                                     [&p](const ProblemParetoOptions& x) { return p.Pareto(x); });
  }

 private:
  std::unique_ptr<ProblemApi> p_;
};

}  // namespace
}  // namespace dobtc::python

PYBIND11_MODULE(dobtc, m) {
  using dobtc::python::PyProblem;
  m.doc() =
      "dobtc: disturbance-observer-based terminal sliding mode control, simulated, checked and "
      "tuned (the dobtc CLI's library). dobtc.load(path) reads a channel or vehicle problem.\n"
      "Bad input, a wrongly typed argument too, raises ValueError with one line naming the key "
      "('budget: must be an integer in 1..1000000000, got 'x' (str)'). Integers are ints or "
      "numpy integers (not bools, not floats such as 3000.0).";
  m.attr("__version__") = DOBTC_VERSION;
  // Bad input: ValueError with the CLI's one-line message (without its "dobtc: ").
  py::register_exception_translator([](std::exception_ptr e) {
    try {
      if (e) std::rethrow_exception(e);
    } catch (const dobtc::InputError& x) {
      PyErr_SetString(PyExc_ValueError, x.what());
    } catch (const std::invalid_argument& x) {
      PyErr_SetString(PyExc_ValueError, dobtc::InputError::OneLine(x.what()).c_str());
    }
  });
  py::class_<PyProblem>(m, "Problem",
                        "A problem file of either kind (SPEC 8 channel, SPEC 10 vehicle).")
      .def(py::init([](const py::object& path) { return PyProblem::Load(path); }),
           py::arg("path"))
      .def_property_readonly("kind", &PyProblem::Kind, "'channel' or 'vehicle'")
      .def_property_readonly("name", &PyProblem::Name)
      .def_property_readonly("path", &PyProblem::Path)
      .def_property_readonly("baseline", &PyProblem::Baseline,
                             "the problem's gains in the --gains JSON form")
      .def_property_readonly("scenarios", &PyProblem::Scenarios)
      .def("simulate", &PyProblem::Simulate, py::arg("gains") = py::none(),
           py::arg("trajectory") = false, py::arg("scenario") = 0, py::arg("plant") = 0,
           py::arg("noise") = 0, py::arg("stride") = 1, py::arg("threads") = 2,
           "simulate --json's content; with trajectory=True also 'trajectory': numpy arrays "
           "of one rollout (t, r, xa, xb, U, d, dhat, zeta; vehicles per channel and omega, "
           "omega_cmd, saturated). gains: None or a dict; trajectory: a bool; scenario, plant, "
           "noise, stride, threads: ints")
      .def("check", &PyProblem::Check, py::arg("gains") = py::none(), py::arg("threads") = 2,
           "check --json's content")
      .def("evaluate", &PyProblem::Evaluate, py::arg("gains") = py::make_tuple(py::none()),
           py::arg("threads") = 2,
           "tune's objective of each gain set in gains (a list; None: the baseline), in one "
           "batch: a list of {gains, cost, feasible, max_violation, constraints}, the numbers "
           "the search gives the same points (summary.json's baseline and tuned costs)")
      .def("tune", &PyProblem::Tune, py::arg("budget") = 3000, py::arg("seed") = 1,
           py::arg("threads") = 2, py::arg("algorithm") = "pipeline", py::arg("time_limit") = 0.0,
           py::arg("holdout") = py::none(), py::arg("out") = py::none(),
           py::arg("gains_from") = py::list(), py::arg("progress") = py::none(),
           "summary.json's content; with out=DIR the CLI's files are written there. Ctrl-C "
           "returns the best point so far (interrupted: True). progress: None or a callable, "
           "called on this thread with the newest report at most 4 times a second (and the last "
           "when the run ends, if not yet given): {evaluations, "
           "budget, elapsed, best_cost (None until feasible), stage}; if it raises, the tune "
           "stops as on Ctrl-C and the exception is raised")
      .def("pareto", &PyProblem::Pareto, py::arg("metric") = "tv_per_s", py::arg("points") = 8,
           py::arg("budget") = 3000, py::arg("seed") = 1, py::arg("threads") = 2,
           py::arg("holdout") = py::none(), py::arg("out") = py::none(),
           py::arg("progress") = py::none(),
           "front.json's content; with out=DIR the CLI's files are written there (front.json, "
           "front.csv, point-NN.json, front.png). Ctrl-C returns the rungs run so far. progress: "
           "as tune's, with {rung, rungs, rung_name, evaluations, budget, elapsed, tune} "
           "(evaluations over the whole ladder, tune the running rung's own)");
  m.def("load", [](const py::object& path) { return PyProblem::Load(path); }, py::arg("path"),
        "Reads a problem file (TOML) of either kind.");
}
