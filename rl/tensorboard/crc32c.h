// CRC-32C (Castagnoli), the checksum of TFRecord files, and the masking TFRecord applies to it.
// The abseil here predates absl/crc, hence our own.
#ifndef GYMRPC_RL_TENSORBOARD_CRC32C_H_
#define GYMRPC_RL_TENSORBOARD_CRC32C_H_

#include <cstdint>
#include <string_view>

namespace gymrpc::tensorboard {

uint32_t Crc32c(std::string_view data);

// TFRecord stores masked CRCs, so that a CRC of data that itself holds CRCs stays well mixed.
inline uint32_t MaskedCrc32c(std::string_view data) {
  const uint32_t crc = Crc32c(data);
  return ((crc >> 15) | (crc << 17)) + 0xa282ead8u;
}

}  // namespace gymrpc::tensorboard

#endif  // GYMRPC_RL_TENSORBOARD_CRC32C_H_
