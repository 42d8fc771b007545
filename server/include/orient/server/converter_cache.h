// ConverterCache: the converters of recent spec pairs, so that a call whose specs were seen
// before neither parses them nor builds a Converter again. Bounded (least recently used
// entries go first) and safe from any thread.
//
//   ConverterCache cache(256);
//   ORIENT_ASSIGN_OR_RETURN(std::shared_ptr<const ConverterCache::Entry> e,
//                           cache.Get(request.from(), request.to()));
//   e->converter.Convert(...); *response->mutable_conversion() = e->info;
//
// The key is the wire specs as sent (the text, or the structured message's bytes), so equal
// specs spelled differently ("ypr" and "euler:ZYX") are two entries of the same converter.
// Bad specs are not cached: each such call pays for its error message.
#ifndef ORIENT_SERVER_CONVERTER_CACHE_H_
#define ORIENT_SERVER_CONVERTER_CACHE_H_

#include <cstddef>
#include <list>
#include <memory>
#include <string>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "orient/core/convert.h"
#include "orient/v1/convert.pb.h"
#include "orient/v1/spec.pb.h"

namespace orient::server {

class ConverterCache {
 public:
  struct Entry {
    Converter converter;
    v1::ConversionInfo info;  // FillConversionInfo of the converter, ready to copy
  };

  // Keeps at most `capacity` entries (at least 1).
  explicit ConverterCache(size_t capacity);

  // The converter from `from` to `to`. Errors: those of SpecFromProto ("from: …", "to: …")
  // and Converter::Create.
  absl::StatusOr<std::shared_ptr<const Entry>> Get(const v1::Spec& from, const v1::Spec& to);

  size_t size();

 private:
  using Lru = std::list<std::pair<std::string, std::shared_ptr<const Entry>>>;

  const size_t capacity_;
  absl::Mutex mu_;
  Lru lru_ ABSL_GUARDED_BY(mu_);  // most recently used first
  absl::flat_hash_map<std::string, Lru::iterator> index_ ABSL_GUARDED_BY(mu_);
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_CONVERTER_CACHE_H_
