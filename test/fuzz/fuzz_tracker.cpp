// libFuzzer harness for the core's entry points (docs/RELIABILITY.md): Params::set,
// Tracker::setParams, init (box and affine state), update and stop, on frames of arbitrary size
// (0x0 up to 20000 a side, memory bounded), depth, channel count and content, with boxes and
// parameter values that include NaN, infinities, negatives and huge numbers.
//
// Invariants checked on every call (a violation aborts, which libFuzzer reports as a crash):
//   - nothing crashes, throws or trips AddressSanitizer / UndefinedBehaviorSanitizer;
//   - Params::set refusing a value says why; Tracker::setParams refuses exactly the sets that
//     Params::validate() refuses, says why, and keeps the old set;
//   - a result with ok = false has a non-empty error; update before init (or after stop, or after
//     a size change) is refused;
//   - a result with ok = true has a finite state, box, corners and candidates, a box of positive
//     size, confidence / occlusion ratio / candidate confidence in [0, 1], and (for update) a
//     centre inside the frame.
//
// The same LLVMFuzzerTestOneInput is compiled without -fsanitize=fuzzer into test_fuzz_corpus,
// which replays test/fuzz/corpus/ in the ordinary and the sanitizer test runs.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "sht_tracker/params.hpp"
#include "sht_tracker/tracker.hpp"

namespace {

// Prints the broken invariant and aborts: libFuzzer saves the input as a crash, the corpus
// regression test dies with the message.
#define FUZZ_CHECK(cond, what)                                                               \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::fprintf(stderr, "fuzz_tracker: invariant failed at line %d: %s (%s)\n", __LINE__, \
                   #cond, std::string(what).c_str());                                        \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)

// Reads the fuzz bytes front to back; 0 once they run out. Written here rather than taking
// clang's FuzzedDataProvider because the corpus replay is also built by gcc, which lacks it.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint16_t u16() { return static_cast<uint16_t>(u8() | (u8() << 8)); }
  uint32_t u32() { return static_cast<uint32_t>(u16()) | (static_cast<uint32_t>(u16()) << 16); }
  double rawDouble() {  // any bit pattern: NaN payloads, infinities, denormals, huge values
    const uint64_t bits = static_cast<uint64_t>(u32()) | (static_cast<uint64_t>(u32()) << 32);
    double v;
    std::memcpy(&v, &bits, sizeof(v));
    return v;
  }
  double unit() { return u16() / 65535.0; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// Values at the edges of what a double, an int and the tracker's limits allow.
double specialValue(uint8_t k, double scale) {
  const double table[] = {0.0,
                          -0.0,
                          1.0,
                          -1.0,
                          kNan,
                          kInf,
                          -kInf,
                          1e308,
                          -1e308,
                          2.0,
                          1.999,
                          4.9e-324,
                          2147483648.0,
                          -2147483649.0,
                          0.5 * scale,
                          scale,
                          scale - 1.0,
                          4.0 * scale,
                          4.0 * scale + 1.0,
                          1e-9,
                          8.0,
                          7.0,
                          16384.0,
                          16385.0};
  return table[k % (sizeof(table) / sizeof(table[0]))];
}

const int kDepths[] = {CV_8U, CV_16U, CV_32F, CV_64F, CV_8S, CV_16S, CV_32S};

// A frame's description: decoded once, rendered for each update with a moving object.
struct FrameSpec {
  int width = 0;
  int height = 0;
  int depth = CV_8U;
  int channels = 3;
  int pattern = 0;
  uint32_t seed = 0;
  bool submatrix = false;  // non-continuous view into a larger buffer
};

FrameSpec decodeFrame(ByteReader* in) {
  FrameSpec f;
  const uint8_t size_class = in->u8();
  const auto side = [&](uint8_t cls) {
    const uint16_t v = in->u16();
    switch (cls & 3) {
      case 0:
        return static_cast<int>(v % 16);  // around the 8-pixel minimum
      case 1:
        return 16 + static_cast<int>(v % 385);  // ordinary camera crops
      case 2:
        return static_cast<int>(v % 2049);  // up to 2048
      default:
        return static_cast<int>(v % 20001);  // past the 16384 limit (area capped)
    }
  };
  f.width = side(size_class);
  f.height = side(static_cast<uint8_t>(size_class >> 2));
  const uint8_t type = in->u8();
  f.depth = kDepths[(type & 0x0f) % 7];
  f.channels = 1 + (type >> 4) % 5;
  f.pattern = in->u8() % 6;
  f.seed = in->u32();
  f.submatrix = (size_class & 0x80) != 0;
  // Memory bound: at most 24 MiB of pixels (a 2048x2048 BGR frame is 12 MiB).
  const size_t elem = CV_ELEM_SIZE(CV_MAKETYPE(f.depth, f.channels));
  const size_t budget = size_t(24) << 20;
  if (f.width > 0 && size_t(f.width) * size_t(std::max(f.height, 1)) * elem > budget) {
    f.height = static_cast<int>(std::max<size_t>(1, budget / (size_t(f.width) * elem)));
  }
  return f;
}

// Fills through a one-channel view: cv::Scalar holds at most 4 channels, frames here up to 5.
void fillValue(cv::Mat m, double v) { m.reshape(1).setTo(cv::Scalar::all(v)); }
void fillUniform(cv::RNG* rng, cv::Mat m, double lo, double hi) {
  cv::Mat plane = m.reshape(1);
  rng->fill(plane, cv::RNG::UNIFORM, lo, hi);
}

// Renders the frame: background pattern plus (pattern 4) a textured object at `object`.
cv::Mat renderFrame(const FrameSpec& f, const cv::Rect& object, uint32_t frame_index) {
  const int type = CV_MAKETYPE(f.depth, f.channels);
  if (f.width <= 0 || f.height <= 0) {
    return f.width == 0 && f.height == 0 ? cv::Mat() : cv::Mat(f.height, f.width, type);
  }
  cv::Mat full(f.height + (f.submatrix ? 3 : 0), f.width + (f.submatrix ? 5 : 0), type);
  cv::Mat image = f.submatrix ? full(cv::Rect(2, 1, f.width, f.height)) : full;
  cv::RNG rng(uint64_t(f.seed) * 2654435761u + frame_index + 1);
  const double hi = f.depth == CV_8U ? 255.0 : f.depth == CV_16U ? 65535.0 : 1.0;
  switch (f.pattern) {
    case 0:
      fillValue(image, rng.uniform(0.0, hi));
      break;
    case 1:
      fillUniform(&rng, image, 0.0, hi);
      break;
    case 2:
      for (int y = 0; y < image.rows; ++y) {
        fillValue(image.row(y), hi * y / std::max(1, image.rows - 1));
      }
      break;
    case 3:
      fillValue(image, 0.0);
      for (int y = 0; y < image.rows; y += 8) {
        for (int x = (y / 8) % 2 * 8; x < image.cols; x += 16) {
          fillValue(image(cv::Rect(x, y, std::min(8, image.cols - x), std::min(8, image.rows - y))),
                    hi);
        }
      }
      break;
    case 4: {
      fillUniform(&rng, image, 0.0, 0.3 * hi);
      const cv::Rect r = object & cv::Rect(0, 0, image.cols, image.rows);
      if (r.area() > 0) {
        cv::RNG texture(f.seed);  // the same texture every frame: a trackable object
        fillUniform(&texture, image(r), 0.5 * hi, hi);
      }
      break;
    }
    default:  // extremes: NaN / inf for floating point, the type's max otherwise
      if (f.depth == CV_32F || f.depth == CV_64F) {
        fillValue(image, (frame_index % 2) ? kNan : kInf);
      } else {
        fillValue(image, 1e30);  // saturates to the type's maximum
      }
      break;
  }
  return image;
}

cv::Rect2d decodeBox(ByteReader* in, const FrameSpec& f) {
  const uint8_t mode = in->u8() % 4;
  const double w = std::max(f.width, 1);
  const double h = std::max(f.height, 1);
  switch (mode) {
    case 0: {  // inside the frame, ordinary proportions
      const double bw = 2.0 + in->unit() * 0.5 * w;
      const double bh = 2.0 + in->unit() * 0.5 * h;
      return {in->unit() * (w - bw), in->unit() * (h - bh), bw, bh};
    }
    case 1:  // anything a double can hold
      return {in->rawDouble(), in->rawDouble(), in->rawDouble(), in->rawDouble()};
    case 2:  // edge values per coordinate
      return {specialValue(in->u8(), w), specialValue(in->u8(), h), specialValue(in->u8(), w),
              specialValue(in->u8(), h)};
    default:  // partly outside: offsets of up to twice the frame
      return {(in->unit() * 4.0 - 2.0) * w, (in->unit() * 4.0 - 2.0) * h, in->unit() * 3.0 * w,
              in->unit() * 3.0 * h};
  }
}

sht::AffineState decodeState(ByteReader* in, const FrameSpec& f) {
  sht::AffineState s;
  const bool raw = in->u8() & 1;
  const auto value = [&](double sane) { return raw ? in->rawDouble() : sane; };
  s.cx = value(in->unit() * f.width);
  s.cy = value(in->unit() * f.height);
  s.rotation = value((in->unit() - 0.5) * 7.0);
  s.scale = value(in->unit() * 4.0);
  s.aspect = value(in->unit() * 4.0);
  s.skew = value((in->unit() - 0.5) * 3.0);
  return s;
}

std::string formatDouble(double v) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

// Applies up to three overrides through Params::set (by table index, arbitrary text).
void applyOverrides(ByteReader* in, sht::Params* p) {
  const std::vector<sht::ParamInfo>& table = sht::paramTable();
  const int count = in->u8() % 4;
  for (int i = 0; i < count; ++i) {
    const size_t index = in->u8() % (table.size() + 1);
    const std::string name = index < table.size() ? table[index].name : "no_such_parameter";
    const double lo = index < table.size() ? table[index].min_value : 0.0;
    const double hi = index < table.size() ? table[index].max_value : 1.0;
    std::string text;
    switch (in->u8() % 4) {
      case 0: {  // inside the range (rounded for whole-number parameters)
        double v = lo + in->unit() * (hi - lo);
        if (index < table.size() && table[index].type != sht::ParamType::kDouble) v = std::round(v);
        text = formatDouble(v);
        break;
      }
      case 1: {
        const double edges[] = {lo,
                                hi,
                                lo - 1.0,
                                hi + 1.0,
                                std::nextafter(lo, -kInf),
                                std::nextafter(hi, kInf),
                                kNan,
                                kInf,
                                -kInf,
                                0.0,
                                -0.0,
                                1e308};
        text = formatDouble(edges[in->u8() % 12]);
        break;
      }
      case 2:
        text = formatDouble(in->rawDouble());
        break;
      default: {
        const char* words[] = {"",   "abc", "1e999", "0x10", "true", "false", "True", "2",
                               " 1", "1 ",  "nan",   "-nan", "inf",  "1.5",   "-0",   "1e-320"};
        text = words[in->u8() % 16];
        break;
      }
    }
    const sht::Params before = *p;
    std::string error;
    if (!p->set(name, text, &error)) {
      FUZZ_CHECK(!error.empty(), name + "=" + text);
      for (const sht::ParamInfo& info : table) {
        FUZZ_CHECK(info.read(*p) == info.read(before) ||
                       (std::isnan(info.read(*p)) && std::isnan(info.read(before))),
                   "Params::set changed " + info.name + " while refusing " + name);
      }
    }
  }
}

bool sameParams(const sht::Params& a, const sht::Params& b) {
  for (const sht::ParamInfo& info : sht::paramTable()) {
    if (info.read(a) != info.read(b)) return false;
  }
  return true;
}

// Tracker::setParams must refuse exactly the sets validate() refuses, and keep the old set.
void checkedSetParams(sht::Tracker* tracker, const sht::Params& p) {
  const sht::Params pending_before = tracker->pendingParams();
  const sht::Params active_before = tracker->params();
  std::string error;
  const bool accepted = tracker->setParams(p, &error);
  const std::vector<std::string> problems = p.validate();
  FUZZ_CHECK(accepted == problems.empty(), problems.empty()
                                               ? "valid set refused: " + error
                                               : "invalid set accepted: " + problems.front());
  if (!accepted) {
    FUZZ_CHECK(!error.empty(), "setParams refused without a message");
    FUZZ_CHECK(sameParams(tracker->pendingParams(), pending_before), "refused set half-applied");
    FUZZ_CHECK(sameParams(tracker->params(), active_before), "refused set half-applied");
  }
  FUZZ_CHECK(tracker->params().valid(), "active parameters invalid after setParams");
}

bool finite(const sht::AffineState& s) {
  return std::isfinite(s.cx) && std::isfinite(s.cy) && std::isfinite(s.rotation) &&
         std::isfinite(s.scale) && std::isfinite(s.aspect) && std::isfinite(s.skew);
}

bool inUnit(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }

void checkResult(const sht::TrackResult& r, const sht::Tracker& tracker, bool is_update,
                 const cv::Mat& image) {
  if (!r.ok) {
    FUZZ_CHECK(!r.error.empty(), "rejected without a message");
    return;
  }
  FUZZ_CHECK(r.error.empty(), "ok result with an error: " + r.error);
  FUZZ_CHECK(tracker.tracking(), "ok result but not tracking");
  FUZZ_CHECK(finite(r.state), "non-finite state");
  FUZZ_CHECK(std::isfinite(r.box.x) && std::isfinite(r.box.y) && std::isfinite(r.box.width) &&
                 std::isfinite(r.box.height),
             "non-finite box");
  FUZZ_CHECK(r.box.width > 0.0 && r.box.height > 0.0, "box of zero size");
  for (const cv::Point2d& c : r.corners) {
    FUZZ_CHECK(std::isfinite(c.x) && std::isfinite(c.y), "non-finite corner");
  }
  for (const sht::AffineState& c : r.candidates) FUZZ_CHECK(finite(c), "non-finite candidate");
  FUZZ_CHECK(inUnit(r.confidence), "confidence " + formatDouble(r.confidence));
  FUZZ_CHECK(inUnit(r.occlusion_ratio), "occlusion ratio " + formatDouble(r.occlusion_ratio));
  FUZZ_CHECK(inUnit(r.best_candidate_confidence),
             "candidate confidence " + formatDouble(r.best_candidate_confidence));
  FUZZ_CHECK(r.status != sht::TrackStatus::kNoTarget, "ok result with status no_target");
  if (is_update) {
    FUZZ_CHECK(r.state.cx >= 0.0 && r.state.cx <= image.cols - 1.0 && r.state.cy >= 0.0 &&
                   r.state.cy <= image.rows - 1.0,
               "centre " + formatDouble(r.state.cx) + "," + formatDouble(r.state.cy) +
                   " outside the frame");
  }
  // The display images are views of internal buffers: touch them.
  for (const cv::Mat* m :
       {&tracker.saliencyMap(), &tracker.binarySaliencyMap(), &tracker.superpixelImage()}) {
    if (!m->empty()) (void)cv::sum(*m);
  }
}

// Parameters that exercise every code path at a fraction of the default cost (a fuzz run wants
// thousands of executions, the default 600 particles make one frame cost ~0.1 s under ASan).
sht::Params cheapParams() {
  sht::Params p;
  p.num_particles = 40;
  p.template_size = 16;
  p.max_basis = 4;
  p.update_interval = 2;
  p.saliency_size = 48;
  p.num_superpixel_candidates = 6;
  p.superpixel_patch_size = 16;
  p.num_superpixels = 6;
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::setNumThreads(0);  // deterministic and cheap; the node runs the core on one thread too
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ByteReader in(data, size);
  cv::theRNG() = cv::RNG(0x5eed);  // any OpenCV-internal draw repeats for the same input
  const uint8_t profile = in.u8();
  const sht::Params base = (profile & 1) ? sht::Params() : cheapParams();
  FUZZ_CHECK(base.valid(), "base parameters invalid");

  sht::Tracker tracker(base);
  sht::Params requested = base;
  if (profile & 2) requested.use_global_search = false;
  if (profile & 4) requested.use_superpixel_matching = false;
  if (profile & 8) requested.use_refinement = false;
  if (profile & 16) requested.superpixel_mode = 1;
  applyOverrides(&in, &requested);
  checkedSetParams(&tracker, requested);

  // Update before init is refused.
  FrameSpec spec = decodeFrame(&in);
  cv::Rect2d box = decodeBox(&in, spec);
  cv::Rect object(0, 0, 0, 0);
  const auto objectAt = [](const cv::Rect2d& b) {
    const auto clampInt = [](double v) {
      return std::isfinite(v) ? static_cast<int>(std::max(-1e6, std::min(1e6, v))) : 0;
    };
    return cv::Rect(clampInt(b.x), clampInt(b.y), clampInt(b.width), clampInt(b.height));
  };
  object = objectAt(box);
  uint32_t frame_index = 0;
  cv::Mat image = renderFrame(spec, object, frame_index++);
  {
    const sht::TrackResult r = tracker.update(image);
    FUZZ_CHECK(!r.ok && !r.error.empty(), "update before init accepted");
  }
  sht::TrackResult r =
      (profile & 32) ? tracker.init(image, decodeState(&in, spec)) : tracker.init(image, box);
  checkResult(r, tracker, false, image);

  // Frames at the top of the parameter ranges (5000 particles of 64x64, 1000 SLIC patches of
  // 256x256) take tens of seconds under ASan: one update shows what they break, more only slow
  // the search down.
  const sht::Params& used = tracker.params();
  const double work = double(used.num_particles) * used.template_size * used.template_size +
                      double(used.num_superpixel_candidates) * used.superpixel_patch_size *
                          used.superpixel_patch_size;
  const int ops = work > 4e6 ? 1 : 1 + in.u8() % 6;
  for (int op = 0; op < ops; ++op) {
    const uint8_t code = in.u8() % 8;
    if (code <= 2) {  // next frame, object moved by a few pixels
      object.x += static_cast<int>(in.u8() % 9) - 4;
      object.y += static_cast<int>(in.u8() % 9) - 4;
      image = renderFrame(spec, object, frame_index++);
      const bool was_tracking = tracker.tracking();
      r = tracker.update(image);
      if (!was_tracking) FUZZ_CHECK(!r.ok, "update accepted while not tracking");
      checkResult(r, tracker, true, image);
    } else if (code == 3 || code == 7) {  // a frame of another size (3) or type (7)
      const cv::Size old_size = image.size();
      const FrameSpec next = decodeFrame(&in);
      if (code == 3) {
        spec = next;
      } else {
        spec.depth = next.depth;
        spec.channels = next.channels;
      }
      image = renderFrame(spec, object, frame_index++);
      r = tracker.update(image);
      if (image.size() != old_size && !image.empty()) {
        FUZZ_CHECK(!r.ok, "frame of another size accepted");
      }
      checkResult(r, tracker, true, image);
    } else if (code == 4) {  // re-initialise
      box = decodeBox(&in, spec);
      object = objectAt(box);
      image = renderFrame(spec, object, frame_index++);
      r = tracker.init(image, box);
      checkResult(r, tracker, false, image);
    } else if (code == 5) {
      tracker.stop();
      FUZZ_CHECK(!tracker.tracking(), "tracking after stop");
    } else {  // live parameter change
      sht::Params next = tracker.pendingParams();
      applyOverrides(&in, &next);
      checkedSetParams(&tracker, next);
    }
  }
  return 0;
}
