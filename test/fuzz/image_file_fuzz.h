// The body of the image-file targets (png, pnm, jpeg_file): the input is written to a file in
// /dev/shm (the readers take paths and must see a regular file) and read by every reader of
// io/image_file.h. Invariants beyond "no crash":
//  * probe and read agree: a read succeeds only where the probe did, with the probed size, and
//    dimensions stay within 1..kMaxImageSide with 1 or 3 channels;
//  * a failed read leaves the output empty and gives its pool space back;
//  * every message starts with the file's path;
//  * a lossless image read back from our own writer (PNG, PNM) is the same samples; a JPEG
//    written from it reads back at the same size.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <initializer_list>

#include "core/image.h"
#include "io/image_file.h"
#include "test/fuzz/fuzz_util.h"

namespace lagr::fuzz {

using namespace lagr::io;

// The harness's own sweeps over every sample are kept out of SanitizerCoverage: instrumented,
// each sample's comparison and loop step called back into libFuzzer (__sanitizer_cov_trace_*),
// and for the large images the corpus drifts to (a JPEG of a few kB may code 16 Mpx) that was
// most of the target's time. They are checks, not code under test: coverage there guides
// nothing. ASan still checks every access.
#if defined(__clang__)
#define LAGR_FUZZ_NO_COVERAGE __attribute__((no_sanitize("coverage")))
#else
#define LAGR_FUZZ_NO_COVERAGE
#endif

constexpr size_t kPoolBytes = size_t{96} << 20;
constexpr int kRoundTripMaxPixels = 64 * 64;

struct ImageFuzzState {
  ImagePool pool;
  char input_path[96] = {};
  char output_png[96] = {};
  char output_pnm[96] = {};
  char output_jpg[96] = {};
  ImageFuzzState() {
    Error err;
    LAGR_FUZZ_CHECK(pool.init(kPoolBytes, &err) == Status::kOk, "%s", err.message);
    const int pid = static_cast<int>(getpid());
    snprintf(input_path, sizeof input_path, "/dev/shm/lagr-fuzz-%d.input", pid);
    snprintf(output_png, sizeof output_png, "/dev/shm/lagr-fuzz-%d.png", pid);
    snprintf(output_pnm, sizeof output_pnm, "/dev/shm/lagr-fuzz-%d.pnm", pid);
    snprintf(output_jpg, sizeof output_jpg, "/dev/shm/lagr-fuzz-%d.jpg", pid);
  }
  ~ImageFuzzState() {
    unlink(input_path);
    unlink(output_png);
    unlink(output_pnm);
    unlink(output_jpg);
  }
};

inline ImageFuzzState& image_state() {
  static ImageFuzzState state;
  return state;
}

inline void check_image_error(const Error& err, Status s, const char* path, const char* what) {
  check_error(err, s, what);
  LAGR_FUZZ_CHECK(strncmp(err.message, path, strlen(path)) == 0, "%s: message does not start with the path: %s", what,
                  err.message);
}

template <typename T>
LAGR_FUZZ_NO_COVERAGE bool same_samples(ImageView<const T> a, ImageView<const T> b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) return false;
  for (int y = 0; y < a.height; ++y) {
    if (memcmp(a.row(y), b.row(y), a.row_samples() * sizeof(T)) != 0) return false;
  }
  return true;
}

// The first row of img holding a sample above top, or -1; *value is that sample.
LAGR_FUZZ_NO_COVERAGE inline int first_row_above(ImageView<const uint16_t> img, int top, unsigned* value) {
  const size_t n = static_cast<size_t>(img.width) * static_cast<size_t>(img.channels);
  for (int y = 0; y < img.height; ++y) {
    const uint16_t* row = img.data + static_cast<ptrdiff_t>(y) * img.stride;  // not row(): instrumented
    unsigned m = 0;
    for (size_t i = 0; i < n; ++i) m = row[i] > m ? row[i] : m;
    if (m > static_cast<unsigned>(top)) {
      *value = m;
      return y;
    }
  }
  return -1;
}

// Writes img with our writers and reads it back.
inline void round_trip(ConstImageU8 img, bool lossless) {
  ImageFuzzState& st = image_state();
  Error err;
  const size_t mark = st.pool.mark();
  ImageU8 back;
  if (lossless) {
    for (const char* path : {st.output_png, st.output_pnm}) {
      LAGR_FUZZ_CHECK(write_image(path, img, &err) == Status::kOk, "%s", err.message);
      LAGR_FUZZ_CHECK(read_image(path, st.pool, &back, &err) == Status::kOk, "%s", err.message);
      LAGR_FUZZ_CHECK(same_samples<uint8_t>(img, back), "%s: samples changed in a round trip", path);
      st.pool.release_to(mark);
    }
  }
  LAGR_FUZZ_CHECK(write_image(st.output_jpg, img, &err) == Status::kOk, "%s", err.message);
  LAGR_FUZZ_CHECK(read_image(st.output_jpg, st.pool, &back, &err) == Status::kOk, "%s", err.message);
  LAGR_FUZZ_CHECK(back.width == img.width && back.height == img.height && back.channels == img.channels);
  st.pool.release_to(mark);
}

// `magic` (n bytes) is the format this target is for: other inputs are kept out of its corpus.
inline int fuzz_image_file(const uint8_t* data, size_t size, const uint8_t* magic, size_t magic_bytes, bool lossless) {
  if (size < magic_bytes || memcmp(data, magic, magic_bytes) != 0) return -1;
  ImageFuzzState& st = image_state();
  FILE* f = fopen(st.input_path, "wb");
  LAGR_FUZZ_CHECK(f != nullptr, "cannot write %s", st.input_path);
  LAGR_FUZZ_CHECK(fwrite(data, 1, size, f) == size && fclose(f) == 0);

  ImageInfo info;
  Error err;
  const Status ps = probe_image(st.input_path, &info, &err);
  if (ps != Status::kOk) {
    check_image_error(err, ps, st.input_path, "probe_image");
  } else {
    LAGR_FUZZ_CHECK(info.width >= 1 && info.width <= kMaxImageSide && info.height >= 1 && info.height <= kMaxImageSide,
                    "%dx%d", info.width, info.height);
    LAGR_FUZZ_CHECK(info.channels == 1 || info.channels == 3, "%d channels", info.channels);
    LAGR_FUZZ_CHECK(info.bit_depth == 8 || info.bit_depth == 16, "%d bits", info.bit_depth);
  }

  const unsigned mode = size_mode(size, 6);
  const Channels want = mode % 3 == 0 ? Channels::kAsStored : mode % 3 == 1 ? Channels::kGray : Channels::kRgb;
  const size_t mark = st.pool.mark();
  Status rs;
  if (mode < 3) {
    ImageU8 img;
    rs = read_image(st.input_path, st.pool, &img, &err, want);
    if (rs == Status::kOk) {
      LAGR_FUZZ_CHECK(ps == Status::kOk && img.width == info.width && img.height == info.height,
                      "read %dx%d, probed %dx%d (%s)", img.width, img.height, info.width, info.height, status_name(ps));
      LAGR_FUZZ_CHECK(img.channels == (want == Channels::kAsStored ? info.channels : static_cast<int>(want)));
      if (img.width * img.height <= kRoundTripMaxPixels) round_trip(img, lossless);
      // The same file into a caller's image of the right size, the other channel count.
      // (The harness's own pool may lack room for a second large image: then there is nothing to check.)
      ImageU8 into;
      const Status as = st.pool.alloc(img.width, img.height, img.channels == 1 ? 3 : 1, &into, &err);
      LAGR_FUZZ_CHECK(as == Status::kOk || as == Status::kOutOfMemory, "%s", status_name(as));
      if (as != Status::kOk) {
        st.pool.release_to(mark);
        return 0;
      }
      const Status is = read_image_into(st.input_path, into, &err);
      LAGR_FUZZ_CHECK(is == Status::kOk, "read_image_into after a good read_image: %s", err.message);
      // ... and into one of the wrong size, which must be refused.
      ImageU8 wrong = into;
      wrong.width = into.width > 1 ? into.width - 1 : 2;
      if (wrong.width > into.width) wrong.height = 1;
      const Status ws = read_image_into(st.input_path, wrong, &err);
      LAGR_FUZZ_CHECK(ws == Status::kInvalidArgument, "a destination of the wrong size gave %s", status_name(ws));
    } else {
      LAGR_FUZZ_CHECK(img.empty(), "a failed read returned an image");
      check_image_error(err, rs, st.input_path, "read_image");
    }
  } else {
    ImageU16 img;
    rs = read_image_u16(st.input_path, st.pool, &img, &err, want);
    if (rs == Status::kOk) {
      LAGR_FUZZ_CHECK(ps == Status::kOk && img.width == info.width && img.height == info.height);
      if (info.bit_depth == 8 || info.maxval < 65535) {
        const int top = info.bit_depth == 8 ? 255 : info.maxval;
        unsigned over = 0;
        const int y = first_row_above(img, top, &over);
        LAGR_FUZZ_CHECK(y < 0, "sample %u over %d at row %d", over, top, y);
      }
    } else {
      LAGR_FUZZ_CHECK(img.empty(), "a failed read returned an image");
      check_image_error(err, rs, st.input_path, "read_image_u16");
    }
  }
  st.pool.release_to(mark);
  return 0;
}

}  // namespace lagr::fuzz
