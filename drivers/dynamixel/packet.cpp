#include "drivers/dynamixel/packet.h"

#include <cstdio>
#include <stdexcept>

namespace skygraph::dynamixel {

std::uint8_t checksum(std::uint8_t id, std::uint8_t length, std::uint8_t code,
                      const std::uint8_t* params, std::size_t count) {
  unsigned sum = id + length + code;
  for (std::size_t i = 0; i < count; ++i) sum += params[i];
  return static_cast<std::uint8_t>(~sum & 0xFF);
}

Bytes encodePacket(std::uint8_t id, std::uint8_t code, const Bytes& params) {
  if (params.size() > 253)
    throw std::invalid_argument("a Protocol 1.0 packet holds at most 253 parameters, not " +
                                std::to_string(params.size()));
  const auto length = static_cast<std::uint8_t>(params.size() + 2);
  // Sized once and filled by index (GCC 12 warns falsely on inserts into a fresh vector).
  Bytes p(params.size() + kPacketOverhead + 1);
  p[0] = 0xFF;
  p[1] = 0xFF;
  p[2] = id;
  p[3] = length;
  p[4] = code;
  for (std::size_t i = 0; i < params.size(); ++i) p[5 + i] = params[i];
  p.back() = checksum(id, length, code, params.data(), params.size());
  return p;
}

namespace {
std::uint8_t op(Instruction i) {
  return static_cast<std::uint8_t>(i);
}

Bytes withAddress(std::uint8_t address, const Bytes& data) {
  Bytes params(data.size() + 1);
  params[0] = address;
  for (std::size_t i = 0; i < data.size(); ++i) params[1 + i] = data[i];
  return params;
}
}  // namespace

Bytes ping(std::uint8_t id) {
  return encodePacket(id, op(Instruction::kPing), {});
}

Bytes readData(std::uint8_t id, std::uint8_t address, std::uint8_t count) {
  return encodePacket(id, op(Instruction::kReadData), {address, count});
}

Bytes writeData(std::uint8_t id, std::uint8_t address, const Bytes& data) {
  return encodePacket(id, op(Instruction::kWriteData), withAddress(address, data));
}

Bytes regWrite(std::uint8_t id, std::uint8_t address, const Bytes& data) {
  return encodePacket(id, op(Instruction::kRegWrite), withAddress(address, data));
}

Bytes action(std::uint8_t id) {
  return encodePacket(id, op(Instruction::kAction), {});
}

Bytes reset(std::uint8_t id) {
  return encodePacket(id, op(Instruction::kReset), {});
}

Bytes syncWrite(std::uint8_t address, std::uint8_t data_length,
                const std::vector<SyncWriteEntry>& entries) {
  Bytes params;
  params.reserve(2 + entries.size() * (data_length + 1u));
  params.push_back(address);
  params.push_back(data_length);
  for (const auto& e : entries) {
    if (e.data.size() != data_length)
      throw std::invalid_argument("SYNC_WRITE: servo " + std::to_string(e.id) + " has " +
                                  std::to_string(e.data.size()) + " bytes, the packet " +
                                  std::to_string(data_length));
    params.push_back(e.id);
    params.insert(params.end(), e.data.begin(), e.data.end());
  }
  return encodePacket(kBroadcastId, op(Instruction::kSyncWrite), params);
}

Bytes statusPacket(std::uint8_t id, std::uint8_t error, const Bytes& params) {
  return encodePacket(id, error, params);
}

std::string hex(const std::uint8_t* data, std::size_t count) {
  std::string s;
  char b[4];
  for (std::size_t i = 0; i < count; ++i) {
    std::snprintf(b, sizeof b, i ? " %02X" : "%02X", data[i]);
    s += b;
  }
  return s;
}

std::string describe(const Dropped& d) {
  const std::string n = std::to_string(d.bytes) + (d.bytes == 1 ? " byte" : " bytes");
  const std::string from = d.id >= 0 ? " from id " + std::to_string(d.id) : "";
  switch (d.kind) {
    case Dropped::Kind::kGarbage:
      return n + " of garbage before a packet header";
    case Dropped::Kind::kBadChecksum:
      return "a packet" + from + " with a bad checksum (" + n + ")";
    case Dropped::Kind::kBadLength:
      return "a header" + from + " with an impossible length";
  }
  return n;
}

void PacketParser::feed(const std::uint8_t* data, std::size_t count) {
  buffer_.insert(buffer_.end(), data, data + count);
}

void PacketParser::dropFront(std::size_t n, Dropped::Kind kind, int id) {
  start_ += n;
  // Consecutive garbage is one run of dropped bytes, not one entry per byte.
  if (kind == Dropped::Kind::kGarbage && !dropped_.empty() &&
      dropped_.back().kind == Dropped::Kind::kGarbage)
    dropped_.back().bytes += n;
  else
    dropped_.push_back({kind, n, id});
}

std::optional<Packet> PacketParser::next() {
  for (;;) {
    if (start_ > 4096 || start_ == buffer_.size()) {
      buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
      start_ = 0;
    }
    const std::size_t end = buffer_.size();
    // Skip to a header; a lone 0xFF at the end may be the first half of one.
    std::size_t h = start_;
    while (h < end && !(buffer_[h] == 0xFF && (h + 1 == end || buffer_[h + 1] == 0xFF))) ++h;
    if (h > start_) dropFront(h - start_, Dropped::Kind::kGarbage, -1);
    if (end - start_ < 4) return std::nullopt;
    const std::uint8_t id = buffer_[start_ + 2];
    if (id == 0xFF) {  // 0xFF 0xFF 0xFF: the header starts one byte later
      dropFront(1, Dropped::Kind::kGarbage, -1);
      continue;
    }
    const std::uint8_t length = buffer_[start_ + 3];
    if (length < 2 || length > max_length_) {
      dropFront(length == 0xFF ? 3 : 4, Dropped::Kind::kBadLength, id);
      continue;
    }
    const std::size_t size = length + 4u;
    if (end - start_ < size) return std::nullopt;
    const std::uint8_t* p = buffer_.data() + start_;
    if (checksum(id, length, p[4], p + 5, length - 2u) != p[size - 1]) {
      // A packet cut short swallows the start of the next: look for it inside.
      std::size_t j = 2;
      while (j < size && !(p[j] == 0xFF && (start_ + j + 1 == end || p[j + 1] == 0xFF))) ++j;
      dropFront(j, Dropped::Kind::kBadChecksum, id);
      continue;
    }
    Packet packet{id, p[4], Bytes(p + 5, p + size - 1)};
    start_ += size;
    return packet;
  }
}

std::vector<Dropped> PacketParser::takeDropped() {
  std::vector<Dropped> d;
  d.swap(dropped_);
  return d;
}

std::optional<PacketParser::Partial> PacketParser::partial() const {
  const std::size_t have = buffered();
  if (have == 0) return std::nullopt;
  Partial p;
  p.have = have;
  if (have >= 3) p.id = buffer_[start_ + 2];
  if (have >= 4) p.need = buffer_[start_ + 3] + 4u;
  return p;
}

void PacketParser::clear() {
  buffer_.clear();
  start_ = 0;
  dropped_.clear();
}

}  // namespace skygraph::dynamixel
