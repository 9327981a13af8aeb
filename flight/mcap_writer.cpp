#include "flight/mcap_writer.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <utility>

namespace omnitraj::mcap {

namespace {

// Opcodes (MCAP specification, "Records").
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Primitives: little-endian integers; strings and byte arrays with a uint32 length prefix;
// maps with a uint32 prefix counting the bytes of their entries.
void u8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }

template <class T>
void le(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out.push_back(static_cast<char>(static_cast<std::uint64_t>(v) >> (8 * i) & 0xFF));
}
void u16(std::string& out, std::uint16_t v) { le(out, v); }
void u32(std::string& out, std::uint32_t v) { le(out, v); }
void u64(std::string& out, std::uint64_t v) { le(out, v); }

std::uint32_t length32(std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("an MCAP string, map or schema is longer than 4 GiB");
  return static_cast<std::uint32_t>(n);
}

void str(std::string& out, const std::string& s) {
  u32(out, length32(s.size()));
  out += s;
}

void string_map(std::string& out, const std::map<std::string, std::string>& map) {
  std::string entries;
  for (const auto& [key, value] : map) {
    str(entries, key);
    str(entries, value);
  }
  u32(out, length32(entries.size()));
  out += entries;
}

void count_map(std::string& out, const std::map<std::uint16_t, std::uint64_t>& map) {
  std::string entries;
  for (const auto& [key, value] : map) {
    u16(entries, key);
    u64(entries, value);
  }
  u32(out, length32(entries.size()));
  out += entries;
}

// opcode, uint64 content length, content.
void record(std::string& out, Op op, const std::string& content) {
  u8(out, op);
  u64(out, content.size());
  out += content;
}

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t crc32(const char* data, std::size_t size, std::uint32_t crc) {
  const auto& table = crc_table();
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i)
    crc = table[(crc ^ static_cast<std::uint8_t>(data[i])) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

Writer::Writer(std::string profile, std::string library)
    : profile_(std::move(profile)), library_(std::move(library)) {
  out_.append(kMagic, sizeof kMagic);
  std::string header;
  str(header, profile_);
  str(header, library_);
  record(out_, kHeader, header);
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 const std::string& data) {
  if (definitions_written_) throw std::logic_error("mcap: a schema after the first message");
  if (schemas_.size() >= 0xFFFF) throw std::length_error("mcap: more than 65535 schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, name, encoding, data});
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (definitions_written_) throw std::logic_error("mcap: a channel after the first message");
  if (schema_id > schemas_.size()) throw std::logic_error("mcap: no such schema");
  if (channels_.size() >= 0xFFFF) throw std::length_error("mcap: more than 65535 channels");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  return id;
}

namespace {

std::string schema_record(std::uint16_t id, const std::string& name,
                          const std::string& encoding, const std::string& data) {
  std::string content;
  u16(content, id);
  str(content, name);
  str(content, encoding);
  str(content, data);  // uint32 length + bytes, as a string
  std::string r;
  record(r, kSchema, content);
  return r;
}

std::string channel_record(std::uint16_t id, std::uint16_t schema_id, const std::string& topic,
                           const std::string& encoding,
                           const std::map<std::string, std::string>& metadata) {
  std::string content;
  u16(content, id);
  u16(content, schema_id);
  str(content, topic);
  str(content, encoding);
  string_map(content, metadata);
  std::string r;
  record(r, kChannel, content);
  return r;
}

}  // namespace

void Writer::write_definitions() {
  if (definitions_written_) return;
  definitions_written_ = true;
  for (const Schema& s : schemas_) out_ += schema_record(s.id, s.name, s.encoding, s.data);
  for (const Channel& c : channels_)
    out_ += channel_record(c.id, c.schema_id, c.topic, c.message_encoding, c.metadata);
}

void Writer::add_message(std::uint16_t channel_id, std::uint32_t sequence,
                         std::uint64_t log_time, std::uint64_t publish_time,
                         const std::string& data) {
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::logic_error("mcap: no such channel");
  write_definitions();
  if (chunk_.empty()) {
    chunk_start_ = log_time;
    chunk_end_ = log_time;
  }
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  std::string content;
  u16(content, channel_id);
  u32(content, sequence);
  u64(content, log_time);
  u64(content, publish_time);
  content += data;
  record(chunk_, kMessage, content);

  message_start_ = message_count_ == 0 ? log_time : std::min(message_start_, log_time);
  message_end_ = message_count_ == 0 ? log_time : std::max(message_end_, log_time);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= kChunkBytes) close_chunk();
}

void Writer::close_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{};
  index.start_time = chunk_start_;
  index.end_time = chunk_end_;
  index.offset = out_.size();
  index.records_size = chunk_.size();
  std::string content;
  u64(content, chunk_start_);
  u64(content, chunk_end_);
  u64(content, chunk_.size());                             // uncompressed_size
  u32(content, crc32(chunk_.data(), chunk_.size()));       // uncompressed_crc
  str(content, "");                                        // compression: none
  u64(content, chunk_.size());                             // records, uint64-prefixed
  content += chunk_;
  record(out_, kChunk, content);
  index.length = out_.size() - index.offset;

  // One Message Index per channel in the chunk: (log time, offset in the records) pairs.
  const std::uint64_t indexes_start = out_.size();
  for (const auto& [channel, entries] : chunk_index_) {
    index.message_index_offsets[channel] = out_.size();
    std::string pairs;
    for (const auto& [time, offset] : entries) {
      u64(pairs, time);
      u64(pairs, offset);
    }
    std::string m;
    u16(m, channel);
    u32(m, length32(pairs.size()));
    m += pairs;
    record(out_, kMessageIndex, m);
  }
  index.message_index_length = out_.size() - indexes_start;
  chunks_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
}

std::string Writer::finish() {
  write_definitions();
  close_chunk();

  // DataEnd: the CRC of everything before it, the leading magic included.
  std::string data_end;
  u32(data_end, crc32(out_.data(), out_.size()));
  record(out_, kDataEnd, data_end);

  // The summary: groups of records of one kind, each listed by a Summary Offset.
  const std::uint64_t summary_start = out_.size();
  std::vector<std::pair<Op, std::pair<std::uint64_t, std::uint64_t>>> groups;
  auto group = [&](Op op, const std::string& records) {
    if (records.empty()) return;
    groups.push_back({op, {out_.size(), records.size()}});
    out_ += records;
  };
  std::string records;
  for (const Schema& s : schemas_) records += schema_record(s.id, s.name, s.encoding, s.data);
  group(kSchema, records);
  records.clear();
  for (const Channel& c : channels_)
    records += channel_record(c.id, c.schema_id, c.topic, c.message_encoding, c.metadata);
  group(kChannel, records);
  records.clear();
  {
    std::string s;
    u64(s, message_count_);
    u16(s, static_cast<std::uint16_t>(schemas_.size()));
    u32(s, static_cast<std::uint32_t>(channels_.size()));
    u32(s, 0);  // attachments
    u32(s, 0);  // metadata
    u32(s, static_cast<std::uint32_t>(chunks_.size()));
    u64(s, message_start_);
    u64(s, message_end_);
    count_map(s, channel_counts_);
    record(records, kStatistics, s);
  }
  group(kStatistics, records);
  records.clear();
  for (const ChunkIndex& c : chunks_) {
    std::string s;
    u64(s, c.start_time);
    u64(s, c.end_time);
    u64(s, c.offset);
    u64(s, c.length);
    count_map(s, c.message_index_offsets);
    u64(s, c.message_index_length);
    str(s, "");
    u64(s, c.records_size);  // compressed_size = uncompressed_size: no compression
    u64(s, c.records_size);
    record(records, kChunkIndex, s);
  }
  group(kChunkIndex, records);

  const std::uint64_t summary_offset_start = out_.size();
  for (const auto& [op, range] : groups) {
    std::string s;
    u8(s, op);
    u64(s, range.first);
    u64(s, range.second);
    record(out_, kSummaryOffset, s);
  }

  // Footer: its CRC covers the summary from its start through the footer's own fields before
  // the CRC (opcode and length included).
  u8(out_, kFooter);
  u64(out_, 8 + 8 + 4);
  u64(out_, summary_start);
  u64(out_, summary_offset_start);
  u32(out_, crc32(out_.data() + summary_start, out_.size() - summary_start));
  out_.append(kMagic, sizeof kMagic);
  return std::move(out_);
}

}  // namespace omnitraj::mcap
