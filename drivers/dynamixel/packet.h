// Dynamixel Protocol 1.0 packets: 0xFF 0xFF, id, length (parameters + 2), instruction or error,
// parameters, checksum = ~(id + length + instruction + parameters) & 0xFF.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace skygraph::dynamixel {

using Bytes = std::vector<std::uint8_t>;

enum class Instruction : std::uint8_t {
  kPing = 0x01,
  kReadData = 0x02,
  kWriteData = 0x03,
  kRegWrite = 0x04,
  kAction = 0x05,
  kReset = 0x06,
  kSyncWrite = 0x83,
};

// Every servo obeys a packet sent to this id and none answers it.
constexpr std::uint8_t kBroadcastId = 0xFE;
// The largest id a servo can have (0xFF would read as a third header byte).
constexpr std::uint8_t kMaxServoId = 0xFD;
// Header (2) + id + length + checksum.
constexpr std::size_t kPacketOverhead = 5;

std::uint8_t checksum(std::uint8_t id, std::uint8_t length, std::uint8_t code,
                      const std::uint8_t* params, std::size_t count);

// An instruction packet (host to servo) or a status packet (servo to host): `code` is the
// instruction or the error byte.
Bytes encodePacket(std::uint8_t id, std::uint8_t code, const Bytes& params);

Bytes ping(std::uint8_t id);
Bytes readData(std::uint8_t id, std::uint8_t address, std::uint8_t count);
Bytes writeData(std::uint8_t id, std::uint8_t address, const Bytes& data);
Bytes regWrite(std::uint8_t id, std::uint8_t address, const Bytes& data);
Bytes action(std::uint8_t id = kBroadcastId);
Bytes reset(std::uint8_t id);

// One servo's share of a SYNC_WRITE: its id and `data_length` bytes from the start address.
struct SyncWriteEntry {
  std::uint8_t id = 0;
  Bytes data;
};
// Throws std::invalid_argument when an entry's data is not `data_length` long or the packet
// would not fit in a length byte.
Bytes syncWrite(std::uint8_t address, std::uint8_t data_length,
                const std::vector<SyncWriteEntry>& entries);

Bytes statusPacket(std::uint8_t id, std::uint8_t error, const Bytes& params);

// A whole packet with a good checksum, as the parser found it.
struct Packet {
  std::uint8_t id = 0;
  std::uint8_t code = 0;  // instruction, or error byte of a status packet
  Bytes params;
};

// What the parser threw away, so a driver can say why a reply never came.
struct Dropped {
  enum class Kind { kGarbage, kBadChecksum, kBadLength };
  Kind kind = Kind::kGarbage;
  std::size_t bytes = 0;
  int id = -1;  // the id in the dropped packet's header; -1 for garbage
};

std::string describe(const Dropped& d);
std::string hex(const std::uint8_t* data, std::size_t count);
inline std::string hex(const Bytes& b) {
  return hex(b.data(), b.size());
}

// Finds packets in a byte stream: skips to the next 0xFF 0xFF, rejects bad lengths and bad
// checksums and starts again one byte after the rejected header, so a good packet that a
// broken one swallowed is still found.
class PacketParser {
 public:
  explicit PacketParser(std::size_t max_length = 250) : max_length_(max_length) {}

  void feed(const std::uint8_t* data, std::size_t count);
  void feed(const Bytes& b) { feed(b.data(), b.size()); }
  std::optional<Packet> next();

  // What was dropped since the last call.
  std::vector<Dropped> takeDropped();

  // A packet begun but not complete: its id (-1 before the id arrived), bytes held and needed.
  struct Partial {
    int id = -1;
    std::size_t have = 0;
    std::size_t need = 0;
  };
  std::optional<Partial> partial() const;
  std::size_t buffered() const { return buffer_.size() - start_; }
  void clear();

 private:
  void dropFront(std::size_t n, Dropped::Kind kind, int id);

  std::size_t max_length_;
  Bytes buffer_;
  std::size_t start_ = 0;
  std::vector<Dropped> dropped_;
};

}  // namespace skygraph::dynamixel
