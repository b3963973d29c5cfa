// Golden frames for CiA 301, written from REFERENCE.md §6 by hand.
#include <gtest/gtest.h>

#include "drivers/can/canopen.hpp"
#include "tests/unit/can/golden.hpp"

namespace hesa::can::canopen {
namespace {

using test::frame_is;

TEST(CanopenCodec, CobIds) {
  EXPECT_EQ(emcy_id(5), 0x085u);
  EXPECT_EQ(tpdo_id(0, 5), 0x185u);
  EXPECT_EQ(tpdo_id(3, 5), 0x485u);
  EXPECT_EQ(rpdo_id(0, 5), 0x205u);
  EXPECT_EQ(rpdo_id(3, 127), 0x57Fu);
  EXPECT_EQ(sdo_response_id(5), 0x585u);
  EXPECT_EQ(sdo_request_id(5), 0x605u);
  EXPECT_EQ(heartbeat_id(5), 0x705u);
  EXPECT_FALSE(valid_node(0));
  EXPECT_FALSE(valid_node(128));
  EXPECT_TRUE(valid_node(127));
}

TEST(CanopenCodec, NmtBothDirections) {
  EXPECT_TRUE(frame_is(encode_nmt(NmtCommand::kStart, 5), CanFrame::make(0x000, {0x01, 0x05})));
  EXPECT_TRUE(frame_is(encode_nmt(NmtCommand::kResetCommunication, 0),
                       CanFrame::make(0x000, {0x82, 0x00})));
  EXPECT_TRUE(frame_is(encode_nmt(NmtCommand::kEnterPreOperational, 1),
                       CanFrame::make(0x000, {0x80, 0x01})));
  NmtCommand c{};
  std::uint8_t node = 0;
  ASSERT_EQ(decode_nmt(CanFrame::make(0x000, {0x02, 0x07}), c, node), Reject::kNone);
  EXPECT_EQ(c, NmtCommand::kStop);
  EXPECT_EQ(node, 7);
  EXPECT_EQ(decode_nmt(CanFrame::make(0x000, {0x03, 0x07}), c, node), Reject::kOutOfRange);
  EXPECT_EQ(decode_nmt(CanFrame::make(0x000, {0x01, 0x80}), c, node), Reject::kOutOfRange);
  EXPECT_EQ(decode_nmt(CanFrame::make(0x000, {0x01}), c, node), Reject::kWrongLength);
}

TEST(CanopenCodec, Sync) { EXPECT_TRUE(frame_is(encode_sync(), CanFrame::make(0x080, {}))); }

TEST(CanopenCodec, HeartbeatBothDirections) {
  EXPECT_TRUE(frame_is(encode_heartbeat(3, NmtState::kOperational), CanFrame::make(0x703, {0x05})));
  EXPECT_TRUE(frame_is(encode_heartbeat(3, NmtState::kBootUp), CanFrame::make(0x703, {0x00})));
  EXPECT_TRUE(frame_is(encode_heartbeat(3, NmtState::kPreOperational),
                       CanFrame::make(0x703, {0x7F})));
  NmtState s{};
  ASSERT_EQ(decode_heartbeat(CanFrame::make(0x703, {0x04}), 3, s), Reject::kNone);
  EXPECT_EQ(s, NmtState::kStopped);
  ASSERT_EQ(decode_heartbeat(CanFrame::make(0x703, {0x85}), 3, s), Reject::kNone)
      << "bit 7 is masked";
  EXPECT_EQ(s, NmtState::kOperational);
  EXPECT_EQ(decode_heartbeat(CanFrame::make(0x703, {0x06}), 3, s), Reject::kOutOfRange);
  EXPECT_EQ(decode_heartbeat(CanFrame::make(0x704, {0x05}), 3, s), Reject::kUnknownId);
  EXPECT_EQ(decode_heartbeat(CanFrame::make(0x703, {0x05, 0x00}), 3, s), Reject::kWrongLength);
}

TEST(CanopenCodec, EmcyBothDirections) {
  Emergency e;
  e.error_code = 0x2310;  // continuous over-current
  e.error_register = 0x03;
  e.manufacturer = {0xAA, 0xBB, 0xCC, 0xDD, 0xEE};
  EXPECT_TRUE(frame_is(encode_emcy(2, e),
                       CanFrame::make(0x082, {0x10, 0x23, 0x03, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE})));
  Emergency out;
  ASSERT_EQ(decode_emcy(CanFrame::make(0x082, {0x10, 0x42, 0x09, 0, 0, 0, 0, 0}), 2, out),
            Reject::kNone);
  EXPECT_EQ(out.error_code, 0x4210);
  EXPECT_EQ(out.error_register, 0x09);
  EXPECT_EQ(emcy_class_name(out.error_code), "temperature");
  EXPECT_EQ(emcy_class_name(0x0000), "error reset / no error");
  EXPECT_EQ(emcy_class_name(0xFF01), "device specific");
  EXPECT_EQ(decode_emcy(CanFrame::make(0x082, {0x10, 0x42}), 2, out), Reject::kWrongLength);
  EXPECT_EQ(decode_emcy(CanFrame::make(0x083, {0, 0, 0, 0, 0, 0, 0, 0}), 2, out),
            Reject::kUnknownId);
}

TEST(CanopenCodec, SdoExpeditedDownloadEachSize) {
  // 0x6060:00 = 10 (INT8): 0x2F.
  EXPECT_TRUE(frame_is(encode_sdo_request(1, {SdoKind::kDownloadRequest, 0x6060, 0, 1, 10}),
                       CanFrame::make(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0})));
  // 0x6072:00 = 500 (UINT16): 0x2B.
  EXPECT_TRUE(frame_is(encode_sdo_request(1, {SdoKind::kDownloadRequest, 0x6072, 0, 2, 500}),
                       CanFrame::make(0x601, {0x2B, 0x72, 0x60, 0x00, 0xF4, 0x01, 0, 0})));
  // three bytes: 0x27.
  EXPECT_TRUE(frame_is(encode_sdo_request(1, {SdoKind::kDownloadRequest, 0x2000, 3, 3, 0x123456}),
                       CanFrame::make(0x601, {0x27, 0x00, 0x20, 0x03, 0x56, 0x34, 0x12, 0})));
  // 0x1016:01 = node 1, 30 ms (UINT32): 0x23.
  EXPECT_TRUE(frame_is(encode_sdo_request(1, {SdoKind::kDownloadRequest, 0x1016, 1, 4, 0x0001001E}),
                       CanFrame::make(0x601, {0x23, 0x16, 0x10, 0x01, 0x1E, 0x00, 0x01, 0x00})));
  // Size 1 masks away higher bytes.
  EXPECT_TRUE(frame_is(encode_sdo_request(1, {SdoKind::kDownloadRequest, 0x6060, 0, 1, 0x1234}),
                       CanFrame::make(0x601, {0x2F, 0x60, 0x60, 0x00, 0x34, 0, 0, 0})));
  Sdo s;
  ASSERT_EQ(decode_sdo_request(CanFrame::make(0x601, {0x2B, 0x72, 0x60, 0x00, 0xF4, 0x01, 0xEE, 0xEE}),
                               1, s),
            Reject::kNone);
  EXPECT_EQ(s.kind, SdoKind::kDownloadRequest);
  EXPECT_EQ(s.index, 0x6072);
  EXPECT_EQ(s.subindex, 0);
  EXPECT_EQ(s.size, 2);
  EXPECT_EQ(s.value, 500u) << "bytes beyond the size are ignored";
}

TEST(CanopenCodec, SdoResponsesAndUpload) {
  EXPECT_TRUE(frame_is(encode_sdo_response(1, {SdoKind::kDownloadResponse, 0x6060, 0, 0, 0}),
                       CanFrame::make(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0})));
  EXPECT_TRUE(frame_is(encode_sdo_request(1, {SdoKind::kUploadRequest, 0x6076, 0, 0, 0}),
                       CanFrame::make(0x601, {0x40, 0x76, 0x60, 0x00, 0, 0, 0, 0})));
  EXPECT_TRUE(frame_is(encode_sdo_response(1, {SdoKind::kUploadResponse, 0x6076, 0, 4, 2500}),
                       CanFrame::make(0x581, {0x43, 0x76, 0x60, 0x00, 0xC4, 0x09, 0, 0})));
  EXPECT_TRUE(frame_is(encode_sdo_response(1, {SdoKind::kUploadResponse, 0x6041, 0, 2, 0x0237}),
                       CanFrame::make(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0})));
  EXPECT_TRUE(frame_is(encode_sdo_response(1, {SdoKind::kUploadResponse, 0x6061, 0, 1, 10}),
                       CanFrame::make(0x581, {0x4F, 0x61, 0x60, 0x00, 0x0A, 0, 0, 0})));
  Sdo s;
  ASSERT_EQ(decode_sdo_response(CanFrame::make(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}),
                                1, s),
            Reject::kNone);
  EXPECT_EQ(s.kind, SdoKind::kUploadResponse);
  EXPECT_EQ(s.size, 2);
  EXPECT_EQ(s.value, 0x0237u);
  ASSERT_EQ(decode_sdo_response(CanFrame::make(0x581, {0x60, 0x72, 0x60, 0x00, 0, 0, 0, 0}), 1, s),
            Reject::kNone);
  EXPECT_EQ(s.kind, SdoKind::kDownloadResponse);
  EXPECT_EQ(s.index, 0x6072);
}

TEST(CanopenCodec, SdoAbortBothDirections) {
  EXPECT_TRUE(frame_is(encode_sdo_response(1, {SdoKind::kAbort, 0x6072, 0, 0, kAbortNoObject}),
                       CanFrame::make(0x581, {0x80, 0x72, 0x60, 0x00, 0x00, 0x00, 0x02, 0x06})));
  Sdo s;
  ASSERT_EQ(decode_sdo_response(CanFrame::make(0x581, {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06}),
                                1, s),
            Reject::kNone);
  EXPECT_EQ(s.kind, SdoKind::kAbort);
  EXPECT_EQ(s.value, kAbortValueRange);
  EXPECT_EQ(sdo_abort_text(s.value), "invalid value for parameter");
  EXPECT_EQ(sdo_abort_text(0x12345678), "unknown abort code");
}

TEST(CanopenCodec, S29_SdoRejects) {
  Sdo s;
  s.index = 0xBEEF;
  // segmented upload response (0x41): not expedited
  EXPECT_EQ(decode_sdo_response(CanFrame::make(0x581, {0x41, 0x76, 0x60, 0, 8, 0, 0, 0}), 1, s),
            Reject::kOutOfRange);
  EXPECT_EQ(decode_sdo_response(CanFrame::make(0x581, {0x60, 0x76, 0x60, 0}), 1, s),
            Reject::kWrongLength);
  EXPECT_EQ(decode_sdo_response(CanFrame::make(0x582, {0x60, 0x76, 0x60, 0, 0, 0, 0, 0}), 1, s),
            Reject::kUnknownId);
  // a request code arriving as a response
  EXPECT_EQ(decode_sdo_response(CanFrame::make(0x581, {0x2B, 0x76, 0x60, 0, 0, 0, 0, 0}), 1, s),
            Reject::kOutOfRange);
  EXPECT_EQ(s.index, 0xBEEF);
}

TEST(CanopenCodec, PdoMappingSequenceForTpdo1) {
  PdoMapping m;
  m.transmit = true;
  m.number = 0;
  m.transmission_type = 1;
  m.entries[0] = {0x6041, 0, 16};
  m.entries[1] = {0x6077, 0, 16};
  m.entry_count = 2;
  EXPECT_EQ(pdo_length(m), 4u);
  std::array<Sdo, kMaxPdoMappingSteps> steps{};
  const std::size_t n = pdo_mapping_sequence(1, m, steps);
  ASSERT_EQ(n, 7u);
  const CanFrame expected[] = {
      CanFrame::make(0x601, {0x23, 0x00, 0x18, 0x01, 0x81, 0x01, 0x00, 0x80}),  // invalidate
      CanFrame::make(0x601, {0x2F, 0x00, 0x18, 0x02, 0x01, 0x00, 0x00, 0x00}),  // every SYNC
      CanFrame::make(0x601, {0x2F, 0x00, 0x1A, 0x00, 0x00, 0x00, 0x00, 0x00}),  // count 0
      CanFrame::make(0x601, {0x23, 0x00, 0x1A, 0x01, 0x10, 0x00, 0x41, 0x60}),  // 6041 16 bit
      CanFrame::make(0x601, {0x23, 0x00, 0x1A, 0x02, 0x10, 0x00, 0x77, 0x60}),  // 6077 16 bit
      CanFrame::make(0x601, {0x2F, 0x00, 0x1A, 0x00, 0x02, 0x00, 0x00, 0x00}),  // count 2
      CanFrame::make(0x601, {0x23, 0x00, 0x18, 0x01, 0x81, 0x01, 0x00, 0x00}),  // validate
  };
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(frame_is(encode_sdo_request(1, steps[i]), expected[i])) << "step " << i;
  }
}

TEST(CanopenCodec, PdoMappingSequenceForRpdo1) {
  PdoMapping m;
  m.transmit = false;
  m.number = 0;
  m.entries[0] = {0x6040, 0, 16};
  m.entries[1] = {0x6071, 0, 16};
  m.entry_count = 2;
  std::array<Sdo, kMaxPdoMappingSteps> steps{};
  ASSERT_EQ(pdo_mapping_sequence(2, m, steps), 7u);
  EXPECT_TRUE(frame_is(encode_sdo_request(2, steps[0]),
                       CanFrame::make(0x602, {0x23, 0x00, 0x14, 0x01, 0x02, 0x02, 0x00, 0x80})));
  EXPECT_TRUE(frame_is(encode_sdo_request(2, steps[3]),
                       CanFrame::make(0x602, {0x23, 0x00, 0x16, 0x01, 0x10, 0x00, 0x40, 0x60})));
  EXPECT_TRUE(frame_is(encode_sdo_request(2, steps[6]),
                       CanFrame::make(0x602, {0x23, 0x00, 0x14, 0x01, 0x02, 0x02, 0x00, 0x00})));
}

}  // namespace
}  // namespace hesa::can::canopen
