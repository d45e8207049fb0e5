// sht_tracker._tracker: the core's Tracker and MultiTracker for Python (pybind11). Frames are
// numpy arrays as cv2 gives them, read in place where a cv::Mat can describe their memory; the
// GIL is released while the core runs. Built on the exported core (sht_tracker_core, portable),
// through its public headers only.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "sht_tracker/multi_tracker.hpp"
#include "sht_tracker/params.hpp"
#include "sht_tracker/tracker.hpp"
#include "sht_tracker/types.hpp"

#ifndef SHT_PY_CORE_BUILD
#define SHT_PY_CORE_BUILD "portable"
#endif

namespace py = pybind11;

namespace {

// ---- frames ---------------------------------------------------------------------------------

/// A frame for the core: `mat` over the memory of `owner` (the caller's array, or a contiguous
/// copy of it), or `error` when no Mat can describe it (the core is then not called).
struct Frame {
  py::object owner;
  cv::Mat mat;
  std::string error;
  bool copied = false;
};

std::string typeName(py::handle obj) {
  return py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>();
}

// The OpenCV depth of a numpy dtype, or -1 when OpenCV has none. The core names every depth it
// refuses (e.g. "32F"), so each one it can be given is passed on to it.
int cvDepth(const py::dtype& dtype) {
  const char kind = dtype.kind();
  const ssize_t size = dtype.itemsize();
  if (kind == 'u' && size == 1) return CV_8U;
  if (kind == 'i' && size == 1) return CV_8S;
  if (kind == 'u' && size == 2) return CV_16U;
  if (kind == 'i' && size == 2) return CV_16S;
  if (kind == 'i' && size == 4) return CV_32S;
  if (kind == 'f' && size == 2) return CV_16F;
  if (kind == 'f' && size == 4) return CV_32F;
  if (kind == 'f' && size == 8) return CV_64F;
  return -1;
}

// True when a cv::Mat of `channels` channels can read the array's memory as it is: native byte
// order, aligned, channels and pixels packed, rows at a positive step that is a whole number of
// elements (a crop of a larger image qualifies; a flipped or strided view does not).
bool readableInPlace(const py::array& a, ssize_t channels) {
  const ssize_t item = a.itemsize();
  if (!a.dtype().attr("isnative").cast<bool>()) return false;
  if (reinterpret_cast<std::uintptr_t>(a.data()) % static_cast<std::uintptr_t>(item) != 0) {
    return false;
  }
  if (a.ndim() == 3 && a.shape(2) > 1 && a.strides(2) != item) return false;
  const ssize_t pixel = item * channels;
  if (a.shape(1) > 1 && a.strides(1) != pixel) return false;
  if (a.shape(0) > 1 && (a.strides(0) < pixel * a.shape(1) || a.strides(0) % item != 0)) {
    return false;
  }
  return true;
}

/// The frame the core is given for `obj`. Shapes: HxW (one channel) or HxWxC; dtypes with an
/// OpenCV depth go to the core, which accepts 8U and 16U with 1, 3 or 4 channels and names
/// anything else; what no cv::Mat can hold is refused here in the core's words.
Frame toFrame(py::handle obj) {
  Frame f;
  if (obj.is_none()) {
    f.error =
        "image is None (cv2.imread gives None for a file it cannot read, "
        "VideoCapture.read at the end of the video)";
    return f;
  }
  if (!py::isinstance<py::array>(obj)) {
    f.error = "image is a " + typeName(obj) +
              ", not a numpy array (HxW grey, HxWx3 BGR or HxWx4 BGRA, uint8 or uint16)";
    return f;
  }
  py::array a = py::reinterpret_borrow<py::array>(obj);
  if (a.ndim() != 2 && a.ndim() != 3) {
    f.error = "image array has " + std::to_string(a.ndim()) +
              " dimensions, expected 2 (HxW) or 3 (HxWxC)";
    return f;
  }
  const int depth = cvDepth(a.dtype());
  if (depth < 0) {
    f.error = "image dtype " + py::str(a.dtype()).cast<std::string>() +
              " is not supported (8-bit or 16-bit: uint8 or uint16)";
    return f;
  }
  const ssize_t rows = a.shape(0), cols = a.shape(1);
  const ssize_t channels = a.ndim() == 3 ? a.shape(2) : 1;
  f.owner = a;
  if (rows == 0 || cols == 0 || channels == 0) {
    return f;  // an empty Mat: the core says "empty image"
  }
  if (channels > CV_CN_MAX) {
    f.error = "image has " + std::to_string(channels) + " channels, expected 1, 3 or 4";
    return f;
  }
  const ssize_t int_max = std::numeric_limits<int>::max();
  if (rows > int_max || cols > int_max) {
    f.error = "image size " + std::to_string(cols) + "x" + std::to_string(rows) +
              " is outside the supported range of the core";
    return f;
  }
  if (!readableInPlace(a, channels)) {
    py::module_ np = py::module_::import("numpy");
    py::object native = a.attr("dtype").attr("newbyteorder")("=");
    a = np.attr("ascontiguousarray")(a, native);
    f.owner = a;
    f.copied = true;
  }
  const size_t step = a.shape(0) > 1 ? static_cast<size_t>(a.strides(0))
                                     : static_cast<size_t>(cols * channels * a.itemsize());
  f.mat =
      cv::Mat(static_cast<int>(rows), static_cast<int>(cols),
              CV_MAKETYPE(depth, static_cast<int>(channels)), const_cast<void*>(a.data()), step);
  return f;
}

// A frame (or box) refused here is given to the core as an empty frame (or a NaN box), which it
// rejects keeping its state: the result carries the core's status and last estimate, and here
// the reason the module refused it.
void refused(const std::string& error, sht::TrackResult* r) {
  if (!error.empty() && !r->ok) r->error = error;
}

void refusedAll(const std::string& error, const std::vector<int>& known, sht::MultiTrackResult* m) {
  for (sht::TargetResult& t : m->targets) {
    if (std::find(known.begin(), known.end(), t.id) != known.end()) refused(error, &t.result);
  }
}

// ---- boxes ----------------------------------------------------------------------------------

/// An init box: (x, y, w, h), 0-based top-left, or an AffineState. False and *error otherwise.
bool toBox(py::handle obj, cv::Rect2d* box, sht::AffineState* state, bool* is_state,
           std::string* error) {
  *is_state = false;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  *box = cv::Rect2d(nan, nan, nan, nan);  // what the core is given when this fails
  if (py::isinstance<sht::AffineState>(obj)) {
    *state = obj.cast<sht::AffineState>();
    *is_state = true;
    return true;
  }
  const std::string expected = "box must be (x, y, w, h), four numbers, or an AffineState; got ";
  if (py::isinstance<py::str>(obj) || !py::isinstance<py::sequence>(obj)) {
    *error = expected + "a " + typeName(obj);
    return false;
  }
  try {
    py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
    if (py::len(seq) != 4) {
      *error = expected + std::to_string(py::len(seq)) + " values";
      return false;
    }
    double v[4];
    for (size_t i = 0; i < 4; ++i) {
      py::object item = seq[i];  // owned: an array's item is a new object
      if (py::isinstance<py::str>(item)) throw py::type_error("text");
      v[i] = py::float_(py::reinterpret_borrow<py::object>(item)).cast<double>();
    }
    *box = cv::Rect2d(v[0], v[1], v[2], v[3]);
    return true;
  } catch (py::error_already_set&) {
    *error = expected + py::repr(obj).cast<std::string>();
  } catch (py::type_error&) {
    *error = expected + py::repr(obj).cast<std::string>();
  } catch (py::cast_error&) {
    *error = expected + py::repr(obj).cast<std::string>();
  }
  return false;
}

// ---- parameters -----------------------------------------------------------------------------

py::object paramValue(const sht::ParamInfo& info, const sht::Params& p) {
  const double v = info.read(p);
  switch (info.type) {
    case sht::ParamType::kBool:
      return py::bool_(v != 0.0);
    case sht::ParamType::kInt:
      return py::int_(static_cast<long long>(v));
    default:
      return py::float_(v);
  }
}

py::dict paramsDict(const sht::Params& p) {
  py::dict d;
  for (const sht::ParamInfo& info : sht::paramTable()) d[py::str(info.name)] = paramValue(info, p);
  return d;
}

// One value as the text Params::set parses, so that its messages (unknown name, not a number,
// not a whole number, beyond an int's range) are the core's.
std::string paramText(const std::string& name, py::handle v) {
  py::module_ np = py::module_::import("numpy");
  if (py::isinstance<py::bool_>(v) || py::isinstance(v, np.attr("bool_"))) {
    return v.cast<bool>() ? "true" : "false";
  }
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (PyIndex_Check(v.ptr())) return py::str(py::int_(py::reinterpret_borrow<py::object>(v)));
  if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) {
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(v))).cast<std::string>();
  }
  throw py::type_error(name + ": " + py::repr(v).cast<std::string>() + " (a " + typeName(v) +
                       ") is not a number, a boolean or text");
}

/// `base` with the entries of the dict `obj` (None: no change), validated. ValueError with the
/// core's messages on an unknown name or a bad value; TypeError for what is not a dict of names.
sht::Params applyParams(sht::Params base, py::handle obj) {
  if (obj.is_none()) return base;
  if (!py::isinstance<py::dict>(obj)) {
    throw py::type_error(
        "params must be a dict of parameter names (sht_track --list-params) "
        "to values, got a " +
        typeName(obj));
  }
  for (auto item : py::reinterpret_borrow<py::dict>(obj)) {
    if (!py::isinstance<py::str>(item.first)) {
      throw py::type_error("parameter names are strings, got " +
                           py::repr(item.first).cast<std::string>());
    }
    const std::string name = item.first.cast<std::string>();
    std::string error;
    if (!base.set(name, paramText(name, item.second), &error)) throw py::value_error(error);
  }
  const std::vector<std::string> problems = base.validate();
  if (!problems.empty()) {
    std::string all;
    for (const std::string& p : problems) all += (all.empty() ? "" : "; ") + p;
    throw py::value_error(all);
  }
  return base;
}

py::list paramTableList() {
  const sht::Params defaults;
  py::list rows;
  for (const sht::ParamInfo& info : sht::paramTable()) {
    py::dict row;
    row["name"] = info.name;
    row["type"] = info.type == sht::ParamType::kBool  ? "bool"
                  : info.type == sht::ParamType::kInt ? "int"
                                                      : "double";
    row["default"] = paramValue(info, defaults);
    row["min"] = info.min_value;
    row["max"] = info.max_value;
    row["stage"] = info.stage;
    row["needs_reinit"] = info.needs_reinit;
    row["description"] = info.description;
    rows.append(row);
  }
  return rows;
}

// ---- the trackers ---------------------------------------------------------------------------

/// After a call into the core: the frame kept alive for a pending learn. `answered`: the call was
/// an answer that gave the core `frame` to learn from (a rejected answer leaves the earlier frame
/// pending, so the earlier one is kept).
void keepFrame(py::object* held, bool pending, bool answered, const py::object& frame) {
  if (!pending) {
    *held = py::object();
  } else if (answered) {
    *held = frame;
  }
}

/// A core object (sht::Tracker or sht::MultiTracker) for Python: one call at a time (a second
/// Python thread calling the same object waits on `mutex_`, taken with the GIL released), and
/// the frame an answer() read kept alive until its learn() has run.
template <typename Core>
class Guarded {
 protected:
  explicit Guarded(py::handle params) : core_(applyParams(sht::Params(), params)) {}

  // Runs `f` on the core with the GIL released and the lock held; true when a learn is pending
  // after it.
  template <typename F>
  bool run(F&& f) {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    f();
    return core_.learningPending();
  }
  // A call that gives the core no frame to learn from later.
  template <typename F>
  void call(F&& f) {
    keepFrame(&held_, run(std::forward<F>(f)), false, py::object());
  }
  // An answer: the core reads `f`'s pixels until learn() when `answered(result)`.
  template <typename R, typename F, typename A>
  R answerWith(const Frame& f, F&& answer, A&& answered) {
    R r;
    const bool pending = run([&] { r = answer(); });
    keepFrame(&held_, pending, answered(r), f.owner);
    return r;
  }
  // init(box or state) by `init(mat, rect)` / `init(mat, state)`; a refused box or frame gives
  // the core's answer to an empty frame or a NaN box, with the module's reason.
  template <typename I>
  sht::TrackResult initWith(py::handle image, py::handle box, I&& init) {
    cv::Rect2d rect;
    sht::AffineState state;
    bool is_state = false;
    std::string error;
    const bool box_ok = toBox(box, &rect, &state, &is_state, &error);
    Frame f = toFrame(image);
    sht::TrackResult r;
    call([&] { r = is_state ? init(f.mat, state) : init(f.mat, rect); });
    refused(box_ok ? f.error : error, &r);
    return r;
  }
  // setParams over the parameters `current` reads from the core.
  template <typename C>
  void setParamsFrom(py::handle params, C&& current) {
    sht::Params p = read(current);
    p = applyParams(p, params);
    std::string error;
    bool ok = false;
    call([&] { ok = core_.setParams(p, &error); });
    if (!ok) throw py::value_error(error);
  }
  // A quick read of the core under the lock (the GIL held).
  template <typename G>
  auto read(G&& g) -> decltype(g(std::declval<Core&>())) {
    std::lock_guard<std::mutex> lock(mutex_);
    return g(core_);
  }

 public:
  // learn(), its timings added to `timings` (may be null).
  template <typename T>
  void learnInto(T* timings) {
    call([&] { core_.learn(timings); });
  }
  bool learningPending() {
    return read([](Core& c) { return c.learningPending(); });
  }
  py::dict params() {
    return read([](Core& c) { return paramsDict(c.params()); });
  }

 protected:
  // Declared first, destroyed last: the frame an answer() read, until its learn() has run.
  py::object held_;
  std::mutex mutex_;
  Core core_;
};

/// sht::Tracker for Python (Guarded).
class PyTracker : public Guarded<sht::Tracker> {
 public:
  explicit PyTracker(py::handle params) : Guarded(params) {}

  sht::TrackResult init(py::handle image, py::handle box) {
    return initWith(image, box, [this](const cv::Mat& m, const auto& at) {
      return core_.init(m, at);
    });
  }

  sht::TrackResult update(py::handle image) {
    Frame f = toFrame(image);
    sht::TrackResult r;
    call([&] { r = core_.update(f.mat); });
    refused(f.error, &r);
    return r;
  }

  sht::TrackResult answer(py::handle image) {
    Frame f = toFrame(image);
    sht::TrackResult r = answerWith<sht::TrackResult>(
        f, [&] { return core_.answer(f.mat); }, [](const sht::TrackResult& t) { return t.ok; });
    refused(f.error, &r);
    return r;
  }

  void learn(py::object result) {
    learnInto(result.is_none() ? nullptr : result.cast<sht::TrackResult*>());
  }

  void stop() {
    call([&] { core_.stop(); });
  }

  void setParams(py::handle params) {
    setParamsFrom(params, [](sht::Tracker& t) { return t.pendingParams(); });
  }

  double confidenceAt(py::handle image, py::handle box) {
    cv::Rect2d rect;
    sht::AffineState state;
    bool is_state = false;
    std::string error;
    if (!toBox(box, &rect, &state, &is_state, &error)) throw py::value_error(error);
    Frame f = toFrame(image);
    if (!f.error.empty()) throw py::value_error(f.error);
    double c = 0.0;
    bool tracking = false;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      tracking = core_.tracking();
      c = is_state ? core_.confidenceAt(f.mat, state, &error)
                   : core_.confidenceAt(f.mat, rect, &error);
    }
    // NaN when not tracking, as in C++; a frame or box the core refuses raises, as here.
    if (tracking && !error.empty()) throw py::value_error(error);
    return c;
  }

  py::dict pendingParams() {
    return read([](sht::Tracker& t) { return paramsDict(t.pendingParams()); });
  }
  bool tracking() {
    return read([](sht::Tracker& t) { return t.tracking(); });
  }
  sht::AffineState state() {
    return read([](sht::Tracker& t) { return t.state(); });
  }
  py::tuple frameSize() {
    const cv::Size s = read([](sht::Tracker& t) { return t.frameSize(); });
    return py::make_tuple(s.width, s.height);
  }
};

bool anyOk(const sht::MultiTrackResult& m) {
  for (const sht::TargetResult& t : m.targets) {
    if (t.result.ok) return true;
  }
  return false;
}

std::vector<int> toIds(py::handle ids) {
  if (ids.is_none()) return {};
  return ids.cast<std::vector<int>>();
}

/// sht::MultiTracker for Python (Guarded).
class PyMultiTracker : public Guarded<sht::MultiTracker> {
 public:
  explicit PyMultiTracker(py::handle params) : Guarded(params) {}

  sht::TrackResult init(int id, py::handle image, py::handle box) {
    return initWith(image, box, [this, id](const cv::Mat& m, const auto& at) {
      return core_.init(id, m, at);
    });
  }

  bool remove(int id) {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    return core_.remove(id);
  }
  void clear() {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    core_.clear();
  }

  sht::MultiTrackResult update(py::handle image, py::handle ids) {
    return track(image, ids, false);
  }
  sht::MultiTrackResult answer(py::handle image, py::handle ids) {
    return track(image, ids, true);
  }

  void learn(py::object result) {
    learnInto(result.is_none() ? nullptr : result.cast<sht::MultiTrackResult*>());
  }

  void setParams(py::handle params) {
    setParamsFrom(params, [](sht::MultiTracker& m) { return m.params(); });
  }

  bool has(int id) {
    return read([id](sht::MultiTracker& m) { return m.has(id); });
  }
  std::vector<int> ids() {
    return read([](sht::MultiTracker& m) { return m.ids(); });
  }
  size_t size() {
    return read([](sht::MultiTracker& m) { return m.size(); });
  }
  py::object state(int id) {
    std::lock_guard<std::mutex> lock(mutex_);
    const sht::Tracker* t = core_.target(id);
    if (!t) return py::none();
    return py::cast(t->state());
  }

 private:
  // update() or answer() of every target (ids None) or of those named; the targets there were
  // keep the module's reason for a refused frame, the others the core's "unknown id".
  sht::MultiTrackResult track(py::handle image, py::handle ids, bool answer_only) {
    Frame f = toFrame(image);
    const std::vector<int> which = toIds(ids);
    std::vector<int> known;
    auto step = [&] {
      sht::MultiTrackResult m;
      if (answer_only) {
        m = ids.is_none() ? core_.answer(f.mat) : core_.answer(f.mat, which);
      } else {
        m = ids.is_none() ? core_.update(f.mat) : core_.update(f.mat, which);
      }
      known = core_.ids();
      return m;
    };
    // An update leaves nothing pending; an answer's frame is kept until learn().
    sht::MultiTrackResult m = answerWith<sht::MultiTrackResult>(
        f, step, [answer_only](const sht::MultiTrackResult& r) { return answer_only && anyOk(r); });
    refusedAll(f.error, known, &m);
    return m;
  }
};

py::tuple boxTuple(const cv::Rect2d& b) { return py::make_tuple(b.x, b.y, b.width, b.height); }

std::string stateRepr(const sht::AffineState& s) {
  std::ostringstream os;
  os.precision(6);
  os << "AffineState(cx=" << s.cx << ", cy=" << s.cy << ", rotation=" << s.rotation
     << ", scale=" << s.scale << ", aspect=" << s.aspect << ", skew=" << s.skew << ")";
  return os.str();
}

std::string resultRepr(const sht::TrackResult& r) {
  std::ostringstream os;
  os.precision(6);
  if (!r.ok) {
    os << "TrackResult(ok=False, status=" << sht::toString(r.status) << ", error='" << r.error
       << "')";
  } else {
    os << "TrackResult(ok=True, status=" << sht::toString(r.status)
       << ", confidence=" << r.confidence << ", box=(" << r.box.x << ", " << r.box.y << ", "
       << r.box.width << ", " << r.box.height << "))";
  }
  return os.str();
}

}  // namespace

PYBIND11_MODULE(_tracker, m) {
  m.doc() = "The SHT tracking core (sht::Tracker, sht::MultiTracker) over numpy frames.";
  m.attr("core_build") = SHT_PY_CORE_BUILD;

  py::class_<sht::AffineState>(m, "AffineState",
                               "Six-parameter affine state: centre, rotation (radians), scale "
                               "(width / template_size), aspect (height / width), skew.")
      .def(py::init(
               [](double cx, double cy, double rotation, double scale, double aspect, double skew) {
                 return sht::AffineState{cx, cy, rotation, scale, aspect, skew};
               }),
           py::arg("cx") = 0.0, py::arg("cy") = 0.0, py::arg("rotation") = 0.0,
           py::arg("scale") = 1.0, py::arg("aspect") = 1.0, py::arg("skew") = 0.0)
      .def_readwrite("cx", &sht::AffineState::cx)
      .def_readwrite("cy", &sht::AffineState::cy)
      .def_readwrite("rotation", &sht::AffineState::rotation)
      .def_readwrite("scale", &sht::AffineState::scale)
      .def_readwrite("aspect", &sht::AffineState::aspect)
      .def_readwrite("skew", &sht::AffineState::skew)
      .def("__repr__", &stateRepr);

  py::class_<sht::TrackResult>(m, "TrackResult", "One frame's answer (sht::TrackResult).")
      .def_readonly("ok", &sht::TrackResult::ok, "False: the input was rejected, see error")
      .def_readonly("error", &sht::TrackResult::error)
      .def_property_readonly(
          "status", [](const sht::TrackResult& r) { return sht::toString(r.status); },
          "tracking, low_confidence, lost or no_target")
      .def_property_readonly("search_case",
                             [](const sht::TrackResult& r) { return sht::toString(r.search_case); })
      .def_readonly("state", &sht::TrackResult::state)
      .def_property_readonly(
          "box", [](const sht::TrackResult& r) { return boxTuple(r.box); },
          "(x, y, w, h): 0-based top-left, floats")
      .def_property_readonly(
          "corners",
          [](const sht::TrackResult& r) {
            py::array_t<double> a({4, 2});
            auto v = a.mutable_unchecked<2>();
            for (int i = 0; i < 4; ++i) {
              v(i, 0) = r.corners[size_t(i)].x;
              v(i, 1) = r.corners[size_t(i)].y;
            }
            return a;
          },
          "4x2 float64 array: the affine box's corners TL, TR, BR, BL (x, y)")
      .def_readonly("confidence", &sht::TrackResult::confidence)
      .def_readonly("occlusion_ratio", &sht::TrackResult::occlusion_ratio)
      .def_readonly("best_candidate_confidence", &sht::TrackResult::best_candidate_confidence)
      .def_readonly("translation_psr", &sht::TrackResult::translation_psr)
      .def_readonly("translation_response", &sht::TrackResult::translation_response)
      .def_readonly("filter_psr", &sht::TrackResult::filter_psr)
      .def_readonly("candidates", &sht::TrackResult::candidates)
      .def_readonly("saliency_weights_updated", &sht::TrackResult::saliency_weights_updated)
      .def_readonly("recovery_search", &sht::TrackResult::recovery_search)
      .def_readonly("mirrored", &sht::TrackResult::mirrored)
      .def_readonly("timings_ms", &sht::TrackResult::timings_ms,
                    "wall-clock ms per stage, the saliency sub-steps, 'total' (and 'learn')")
      .def_readonly("cpu_timings_ms", &sht::TrackResult::cpu_timings_ms,
                    "CPU ms of the calling thread per stage")
      .def("__repr__", &resultRepr);

  py::class_<sht::MultiTrackResult>(m, "MultiTrackResult",
                                    "The answers of the targets tracked on one frame, by id.")
      .def_property_readonly("ids",
                             [](const sht::MultiTrackResult& mr) {
                               std::vector<int> ids;
                               for (const sht::TargetResult& t : mr.targets) ids.push_back(t.id);
                               return ids;
                             })
      .def_property_readonly(
          "results",
          [](const sht::MultiTrackResult& mr) {
            py::dict d;
            for (const sht::TargetResult& t : mr.targets) {
              d[py::int_(t.id)] = py::cast(t.result);
            }
            return d;
          },
          "{id: TrackResult} (copies)")
      .def(
          "find",
          [](const sht::MultiTrackResult& mr, int id) -> const sht::TrackResult* {
            return mr.find(id);
          },
          py::return_value_policy::reference_internal, "target id's result, None if not tracked")
      .def(
          "__getitem__",
          [](const sht::MultiTrackResult& mr, int id) -> const sht::TrackResult& {
            const sht::TrackResult* r = mr.find(id);
            if (!r) throw py::key_error("target " + std::to_string(id) + " was not tracked");
            return *r;
          },
          py::return_value_policy::reference_internal)
      .def("__contains__",
           [](const sht::MultiTrackResult& mr, int id) { return mr.find(id) != nullptr; })
      .def("__len__", [](const sht::MultiTrackResult& mr) { return mr.targets.size(); })
      .def_readonly("shared_timings_ms", &sht::MultiTrackResult::shared_timings_ms)
      .def_readonly("shared_cpu_timings_ms", &sht::MultiTrackResult::shared_cpu_timings_ms);

  py::class_<PyTracker>(m, "Tracker",
                        "The SHT tracker. params: a dict of parameter names (sht_track "
                        "--list-params, param_table()) to values; ValueError on a bad one.")
      .def(py::init<py::handle>(), py::arg("params") = py::none())
      .def("init", &PyTracker::init, py::arg("frame"), py::arg("box"),
           "Starts tracking box (x, y, w, h; 0-based top-left) or an AffineState in frame.")
      .def("update", &PyTracker::update, py::arg("frame"), "Tracks one frame: answer + learn.")
      .def("answer", &PyTracker::answer, py::arg("frame"),
           "The frame's estimate before the models learn; keep frame unchanged until learn().")
      .def("learn", &PyTracker::learn, py::arg("result") = py::none(),
           "The models learn from the last answer's frame; its timings are added to result.")
      .def("stop", &PyTracker::stop)
      .def("params", &PyTracker::params, "The parameters in force, as a dict.")
      .def("pending_params", &PyTracker::pendingParams,
           "The last accepted set (values that apply at the next init included).")
      .def("set_params", &PyTracker::setParams, py::arg("params"),
           "Changes the named parameters (the others stay); ValueError with the core's message.")
      .def("confidence_at", &PyTracker::confidenceAt, py::arg("frame"), py::arg("box"),
           "The appearance model's confidence in box on frame (NaN when not tracking).")
      .def_property_readonly("tracking", &PyTracker::tracking)
      .def_property_readonly("learning_pending", &PyTracker::learningPending)
      .def_property_readonly("state", &PyTracker::state)
      .def_property_readonly("frame_size", &PyTracker::frameSize,
                             "(width, height) of the init frame");

  py::class_<PyMultiTracker>(m, "MultiTracker",
                             "Several targets, each with an id >= 1, in one stream.")
      .def(py::init<py::handle>(), py::arg("params") = py::none())
      .def("init", &PyMultiTracker::init, py::arg("id"), py::arg("frame"), py::arg("box"),
           "Starts (or re-initialises) target id at box in frame.")
      .def("add", &PyMultiTracker::init, py::arg("id"), py::arg("frame"), py::arg("box"),
           "The same as init.")
      .def("remove", &PyMultiTracker::remove, py::arg("id"), "False when there is no such target.")
      .def("clear", &PyMultiTracker::clear)
      .def("update", &PyMultiTracker::update, py::arg("frame"), py::arg("ids") = py::none(),
           "Tracks every target (or those in ids) on frame.")
      .def("track", &PyMultiTracker::update, py::arg("frame"), py::arg("ids") = py::none(),
           "The same as update.")
      .def("answer", &PyMultiTracker::answer, py::arg("frame"), py::arg("ids") = py::none())
      .def("learn", &PyMultiTracker::learn, py::arg("result") = py::none())
      .def("params", &PyMultiTracker::params)
      .def("set_params", &PyMultiTracker::setParams, py::arg("params"))
      .def("has", &PyMultiTracker::has, py::arg("id"))
      .def("__contains__", &PyMultiTracker::has)
      .def("ids", &PyMultiTracker::ids)
      .def("__len__", &PyMultiTracker::size)
      .def("state", &PyMultiTracker::state, py::arg("id"), "Target id's state, None if absent.")
      .def_property_readonly("learning_pending", &PyMultiTracker::learningPending);

  m.def("param_table", &paramTableList,
        "Every parameter: name, type, default, min, max, stage, needs_reinit, description.");
  m.def("default_params", []() { return paramsDict(sht::Params()); });
  m.def(
      "warm_up",
      []() {
        py::gil_scoped_release release;
        return sht::warmUp();
      },
      "Pays the first init's one-off OpenCV set-up now (sht::warmUp).");
  m.def(
      "frame_read_in_place",
      [](py::handle image) {
        Frame f = toFrame(image);
        return f.error.empty() && !f.mat.empty() && !f.copied;
      },
      py::arg("frame"),
      "True when the core reads this array's memory itself (False: a contiguous copy is made, "
      "or the frame is refused).");
}
