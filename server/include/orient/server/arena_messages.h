// ArenaMessages: a gRPC MessageAllocator that puts a unary call's request and response on one
// protobuf Arena, whose first block lives inside the holder: a small call's messages, strings
// and repeated fields cost one allocation (the holder) instead of one each, and are freed
// together when gRPC releases the call.
//
//   ArenaMessages<v1::ConvertRequest, v1::ConvertResponse> allocator;  // outlives the server
//   service.SetMessageAllocatorFor_Convert(&allocator);
#ifndef ORIENT_SERVER_ARENA_MESSAGES_H_
#define ORIENT_SERVER_ARENA_MESSAGES_H_

#include <google/protobuf/arena.h>
#include <grpcpp/support/message_allocator.h>

#include <cstddef>

namespace orient::server {

template <typename Request, typename Response>
class ArenaMessages final : public grpc::MessageAllocator<Request, Response> {
 public:
  grpc::MessageHolder<Request, Response>* AllocateMessages() override { return new Holder(); }

 private:
  // Room for a one-sample call with its ConversionInfo; a larger batch's fields go into
  // blocks the arena allocates as it grows.
  static constexpr size_t kInlineBytes = 4096;

  class Holder final : public grpc::MessageHolder<Request, Response> {
   public:
    Holder() : arena_(Options(block_)) {
      this->set_request(google::protobuf::Arena::CreateMessage<Request>(&arena_));
      this->set_response(google::protobuf::Arena::CreateMessage<Response>(&arena_));
    }
    void Release() override { delete this; }

   private:
    static google::protobuf::ArenaOptions Options(char* block) {
      google::protobuf::ArenaOptions options;
      options.initial_block = block;
      options.initial_block_size = kInlineBytes;
      return options;
    }

    alignas(std::max_align_t) char block_[kInlineBytes];
    google::protobuf::Arena arena_;  // after block_: built on it, destroyed before it
  };
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_ARENA_MESSAGES_H_
