// An MCAP file built in memory, written by hand per the MCAP specification (mcap.dev/spec):
// Debian packages no MCAP library for C++, and the container is small. The layout is the
// indexed one the reference writers produce, uncompressed:
//   magic, Header, Schema and Channel records, then the messages in Chunks, each chunk followed
//   by its Message Index records, DataEnd (with the data section's CRC-32), the Summary section
//   (Schema, Channel, Statistics and Chunk Index records), Summary Offset records, Footer (with
//   the summary's CRC-32), magic.
// Every chunk carries the CRC-32 of its records; all offsets are from the file's start.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace omnitraj::mcap {

class Writer {
 public:
  // profile: "ros2" for ROS 2 messages; library: who wrote the file.
  Writer(std::string profile, std::string library);

  // Ids from 1 (0 means "no schema" to a channel). Schemas and channels must all be added
  // before the first message.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  // Times in nanoseconds (the log time orders the file's index).
  void add_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                   std::uint64_t publish_time, const std::string& data);

  // The finished file; the writer is spent afterwards.
  std::string finish();

  // A chunk is closed once its records reach this many bytes.
  static constexpr std::size_t kChunkBytes = 4u << 20;

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length, records_size;
  };

  void write_definitions();
  void close_chunk();

  std::string profile_, library_;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::string out_;  // the file so far
  bool definitions_written_ = false;

  // The open chunk: its records, times and each channel's (log time, offset) entries.
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;

  // Statistics.
  std::uint64_t message_count_ = 0, message_start_ = 0, message_end_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
};

// CRC-32 (ISO-HDLC: reflected, polynomial 0xEDB88320, initial and final xor 0xFFFFFFFF), the
// checksum MCAP uses.
std::uint32_t crc32(const char* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace omnitraj::mcap
