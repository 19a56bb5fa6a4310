#include "core/image.h"

#include <cstdlib>
#include <cstring>

namespace lagr {

namespace {

size_t round_up(size_t v, size_t a) { return (v + a - 1) / a * a; }

}  // namespace

size_t image_footprint_bytes(int width, int height, int channels, size_t sample_bytes) {
  const size_t stride = round_up(static_cast<size_t>(width) * channels * sample_bytes + kRowPadBytes,
                                 kImageAlignBytes);
  return stride * static_cast<size_t>(height) + kRowPadBytes;
}

ImagePool::~ImagePool() { free(raw_); }

Status ImagePool::init(size_t capacity_bytes, Error* err) {
  if (block_ != nullptr) return fail(err, Status::kInvalidArgument, "image pool already initialised");
  if (capacity_bytes == 0) return fail(err, Status::kInvalidArgument, "image pool of zero bytes");
  const size_t cap = round_up(capacity_bytes, kImageAlignBytes);
  // calloc, not aligned_alloc + memset: a fresh block is zero already and calloc leaves its pages
  // untouched, so a buffer carved for the worst case costs resident memory only where it is used.
  raw_ = static_cast<uint8_t*>(calloc(cap + kImageAlignBytes, 1));
  if (raw_ == nullptr) {
    return fail(err, Status::kOutOfMemory, "cannot reserve %zu bytes for the image pool", cap);
  }
  block_ = raw_ + (kImageAlignBytes - reinterpret_cast<uintptr_t>(raw_) % kImageAlignBytes) % kImageAlignBytes;
  capacity_ = cap;
  used_ = 0;
  clean_from_ = 0;
  return Status::kOk;
}

Status ImagePool::alloc_raw(size_t bytes, void** out, Error* err) {
  const size_t need = round_up(bytes + kRowPadBytes, kImageAlignBytes);
  if (block_ == nullptr || need > capacity_ - used_) {
    return fail(err, Status::kOutOfMemory, "image pool exhausted: %zu of %zu bytes used, %zu more requested",
                used_, capacity_, need);
  }
  *out = block_ + used_;
  // Bytes never handed out are still calloc's zeros; only those a released view may have dirtied
  // are cleared.
  if (used_ < clean_from_) memset(*out, 0, (clean_from_ - used_ < need ? clean_from_ - used_ : need));
  used_ += need;
  if (used_ > clean_from_) clean_from_ = used_;
  return Status::kOk;
}

Status ImagePool::alloc_bytes(int width, int height, int channels, size_t sample_bytes, void** out,
                              size_t* stride_bytes, Error* err) {
  if (width <= 0 || height <= 0 || channels <= 0 || channels > 4) {
    return fail(err, Status::kInvalidArgument, "bad image shape %dx%dx%d", width, height, channels);
  }
  if (width > kMaxImageSide || height > kMaxImageSide) {
    return fail(err, Status::kTooLarge, "image %dx%d exceeds the %d px limit", width, height, kMaxImageSide);
  }
  *stride_bytes = round_up(static_cast<size_t>(width) * channels * sample_bytes + kRowPadBytes, kImageAlignBytes);
  return alloc_raw(*stride_bytes * static_cast<size_t>(height), out, err);
}

void ImagePool::release_to(size_t mark) {
  if (mark <= used_) used_ = mark;
}

}  // namespace lagr
