// RequestScript: how the fuzzer reads its input, a short script of requests to the service's
// handlers. Shared by the fuzzer and the program that writes its seed corpus, so that the
// seeds are scripts the fuzzer reads the way they were written.
//
// A script is a sequence of records, each
//   [kind: 1 byte] [target: 1 byte] [length: 2 bytes, little-endian] [length bytes: the
//   request message, as the server receives it: parsed, or refused as unparsable]
// Two bytes of length, so that a seed can hold what a client may send to cost the server
// most: a 10 KB map, a 10 KB env_id.
// `kind` picks the RPC (RequestKind, modulo its count). `target` picks whose the call is and
// which handle it names: bit 7 set makes the call another client's; the low 7 bits, unless
// they are kFuzzedHandle, replace the request's handle with that of the (target % n)-th
// environment this script has made so far, so that the fuzzer reaches live environments
// without guessing their random handles.
#ifndef GYMRPC_FUZZ_REQUEST_SCRIPT_H_
#define GYMRPC_FUZZ_REQUEST_SCRIPT_H_

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace gymrpc::fuzz {

enum class RequestKind : uint8_t {
  kListEnvs,
  kMake,
  kReset,
  kStep,
  kRender,
  kClose,
  kGetTransitionModel,
  kVectorReset,
  kVectorStep,
  kSession,
  kCount,
};

inline constexpr uint8_t kAnotherClient = 0x80;
inline constexpr uint8_t kFuzzedHandle = 0x7f;

struct Record {
  RequestKind kind;
  uint8_t target;
  std::string_view message;
};

inline constexpr size_t kRecordHeaderBytes = 4;
inline constexpr size_t kMaxRecordMessageBytes = 0xffff;

// Reads records off the front of `script`; false at its end (a truncated record ends it).
inline bool NextRecord(std::string_view& script, Record& record) {
  if (script.size() < kRecordHeaderBytes) return false;
  const size_t length =
      static_cast<uint8_t>(script[2]) | (static_cast<size_t>(static_cast<uint8_t>(script[3])) << 8);
  if (script.size() < kRecordHeaderBytes + length) return false;
  record.kind = static_cast<RequestKind>(static_cast<uint8_t>(script[0]) %
                                         static_cast<uint8_t>(RequestKind::kCount));
  record.target = static_cast<uint8_t>(script[1]);
  record.message = script.substr(kRecordHeaderBytes, length);
  script.remove_prefix(kRecordHeaderBytes + length);
  return true;
}

// One record, for the seed corpus. A message over kMaxRecordMessageBytes cannot be one: that
// aborts.
inline std::string EncodeRecord(RequestKind kind, uint8_t target, const std::string& message) {
  if (message.size() > kMaxRecordMessageBytes) std::abort();
  std::string record;
  record.push_back(static_cast<char>(kind));
  record.push_back(static_cast<char>(target));
  record.push_back(static_cast<char>(message.size() & 0xff));
  record.push_back(static_cast<char>(message.size() >> 8));
  return record + message;
}

}  // namespace gymrpc::fuzz

#endif  // GYMRPC_FUZZ_REQUEST_SCRIPT_H_
