// Image views and the pool they live in.
//
// An ImageView is a non-owning window onto interleaved samples: `channels` samples per pixel,
// rows `stride` elements apart. Views from an ImagePool have 64-byte aligned rows and at least
// kRowPadBytes of readable slack after every row, so vector kernels may over-read a row's tail
// (see kernels/README.md). Crops share their parent's memory and keep its stride.
//
// ImagePool owns one block allocated by init() at start-up; alloc() carves views from it and
// never touches the heap, so frame buffers can be sized once and reused in the frame loop.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/status.h"

namespace lagr {

constexpr size_t kImageAlignBytes = 64;
constexpr size_t kRowPadBytes = 64;
// No image we accept is larger than this on either side (guards readers against absurd headers).
constexpr int kMaxImageSide = 16384;

template <typename T>
struct ImageView {
  T* data = nullptr;
  int width = 0;
  int height = 0;
  int channels = 1;
  ptrdiff_t stride = 0;  // elements from the start of one row to the next

  bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
  T* row(int y) const { return data + static_cast<ptrdiff_t>(y) * stride; }
  T& at(int x, int y, int c = 0) const { return row(y)[static_cast<ptrdiff_t>(x) * channels + c]; }
  size_t row_samples() const { return static_cast<size_t>(width) * channels; }
  bool same_size(int w, int h) const { return width == w && height == h; }
  template <typename U>
  bool same_size(const ImageView<U>& o) const {
    return width == o.width && height == o.height;
  }

  // A sub-window; the caller keeps it inside the parent.
  ImageView crop(int x, int y, int w, int h) const {
    ImageView v = *this;
    v.data = data + static_cast<ptrdiff_t>(y) * stride + static_cast<ptrdiff_t>(x) * channels;
    v.width = w;
    v.height = h;
    return v;
  }
  operator ImageView<const T>() const { return {data, width, height, channels, stride}; }
};

using ImageU8 = ImageView<uint8_t>;
using ImageI16 = ImageView<int16_t>;
using ImageU16 = ImageView<uint16_t>;
using ImageF32 = ImageView<float>;
using ConstImageU8 = ImageView<const uint8_t>;
using ConstImageU16 = ImageView<const uint16_t>;
using ConstImageI16 = ImageView<const int16_t>;
using ConstImageF32 = ImageView<const float>;

// Bytes an image of this shape takes in a pool, padding and alignment included.
size_t image_footprint_bytes(int width, int height, int channels, size_t sample_bytes);

class ImagePool {
 public:
  ImagePool() = default;
  ~ImagePool();
  ImagePool(const ImagePool&) = delete;
  ImagePool& operator=(const ImagePool&) = delete;

  // Allocates the pool's one block. Call once, at start-up.
  // @retval kOk, kInvalidArgument (already initialised or zero), kOutOfMemory
  Status init(size_t capacity_bytes, Error* err = nullptr);

  // Carves a zero-filled view of w x h x channels from the pool.
  // @retval kOk, kInvalidArgument (bad shape), kTooLarge (side > kMaxImageSide),
  //         kOutOfMemory (pool exhausted; the message gives used and requested bytes)
  template <typename T>
  Status alloc(int width, int height, int channels, ImageView<T>* out, Error* err = nullptr) {
    void* p = nullptr;
    size_t stride_bytes = 0;
    Status s = alloc_bytes(width, height, channels, sizeof(T), &p, &stride_bytes, err);
    if (s != Status::kOk) return s;
    out->data = static_cast<T*>(p);
    out->width = width;
    out->height = height;
    out->channels = channels;
    out->stride = static_cast<ptrdiff_t>(stride_bytes / sizeof(T));
    return Status::kOk;
  }

  // Raw aligned bytes (for non-image buffers: feature maps, rings). Zero-filled.
  // @retval kOk, kOutOfMemory
  Status alloc_raw(size_t bytes, void** out, Error* err = nullptr);

  // Scratch use: everything allocated after mark() is released by release_to(mark).
  size_t mark() const { return used_; }
  void release_to(size_t mark);

  size_t used() const { return used_; }
  size_t capacity() const { return capacity_; }

 private:
  Status alloc_bytes(int width, int height, int channels, size_t sample_bytes, void** out,
                     size_t* stride_bytes, Error* err);

  uint8_t* raw_ = nullptr;    // calloc'd, kImageAlignBytes over
  uint8_t* block_ = nullptr;  // raw_ aligned up
  size_t capacity_ = 0;
  size_t used_ = 0;
  size_t clean_from_ = 0;  // bytes at and past this offset have never been handed out (still zero)
};

// Copies samples between views of the same shape (strides may differ).
template <typename T>
void copy_image(ImageView<const T> src, ImageView<T> dst) {
  const size_t n = src.row_samples();
  for (int y = 0; y < src.height; ++y) {
    const T* s = src.row(y);
    T* d = dst.row(y);
    for (size_t i = 0; i < n; ++i) d[i] = s[i];
  }
}

}  // namespace lagr
