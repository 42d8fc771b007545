#include "orient/server/converter_cache.h"

#include <algorithm>

#include "orient/server/proto_convert.h"

namespace orient::server {
namespace {

// One side of the key, length-prefixed so that no two pairs of specs share a key.
void AppendKey(const v1::Spec& spec, std::string* key) {
  const bool text = spec.form_case() == v1::Spec::kText;
  const std::string bytes = text ? std::string() : spec.SerializeAsString();
  const std::string& part = text ? spec.text() : bytes;
  key->push_back(text ? 't' : 's');
  key->append(std::to_string(part.size()));
  key->push_back(':');
  key->append(part);
}

}  // namespace

ConverterCache::ConverterCache(size_t capacity) : capacity_(std::max<size_t>(1, capacity)) {}

absl::StatusOr<std::shared_ptr<const ConverterCache::Entry>> ConverterCache::Get(
    const v1::Spec& from, const v1::Spec& to) {
  // Reused per thread: a hit allocates nothing.
  thread_local std::string key;
  key.clear();
  AppendKey(from, &key);
  AppendKey(to, &key);
  {
    absl::MutexLock lock(&mu_);
    if (auto it = index_.find(key); it != index_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second);
      return it->second->second;
    }
  }
  absl::StatusOr<Spec> from_spec = SpecFromProto(from, "from");
  if (!from_spec.ok()) return from_spec.status();
  absl::StatusOr<Spec> to_spec = SpecFromProto(to, "to");
  if (!to_spec.ok()) return to_spec.status();
  absl::StatusOr<Converter> converter = Converter::Create(*from_spec, *to_spec);
  if (!converter.ok()) return converter.status();
  auto entry = std::make_shared<Entry>(Entry{*std::move(converter), v1::ConversionInfo()});
  FillConversionInfo(entry->converter, &entry->info);

  absl::MutexLock lock(&mu_);
  if (auto it = index_.find(key); it != index_.end()) return it->second->second;  // a race
  lru_.emplace_front(key, entry);
  index_.emplace(key, lru_.begin());
  if (lru_.size() > capacity_) {
    index_.erase(lru_.back().first);
    lru_.pop_back();
  }
  return std::shared_ptr<const Entry>(std::move(entry));
}

size_t ConverterCache::size() {
  absl::MutexLock lock(&mu_);
  return lru_.size();
}

}  // namespace orient::server
