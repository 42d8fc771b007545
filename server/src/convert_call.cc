#include "orient/server/convert_call.h"

#include <memory>

#include "orient/base/status_macros.h"
#include "orient/server/batch_policy.h"
#include "orient/server/proto_convert.h"

namespace orient::server {

absl::Status ConvertCall(const v1::ConvertRequest& request, const ServiceOptions& options,
                         ConverterCache* cache, v1::ConvertResponse* response,
                         ConversionSummary* counts) {
  ORIENT_ASSIGN_OR_RETURN(std::shared_ptr<const ConverterCache::Entry> entry,
                          cache->Get(request.from(), request.to()));
  const Converter& converter = entry->converter;
  ORIENT_RETURN_IF_ERROR(CheckBatchLimit(request.batch(), converter, options));
  // One per thread, its statuses' capacity kept from call to call.
  thread_local BatchReport report;
  ResultWriter sink(response->mutable_result());
  ORIENT_RETURN_IF_ERROR(WithPath(
      "batch",
      converter.Convert(Values(request.batch()), Timestamps(request.batch()), &sink, &report)));
  FinishResult(converter, report, response->mutable_result());
  ORIENT_RETURN_IF_ERROR(CheckResultSize(response->result(), options));
  *response->mutable_conversion() = entry->info;
  response->set_source_id(request.source_id());
  *counts = report.counts;
  return absl::OkStatus();
}

}  // namespace orient::server
