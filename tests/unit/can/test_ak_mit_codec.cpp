// Golden frames for CubeMars AK MIT mode, written from REFERENCE.md §5 by hand:
// u = trunc((x − min)·(2^bits − 1)/(max − min)) after clamping. AK80-9 table:
// P ±12.5 rad, V ±50 rad/s, Kp 0..500, Kd 0..5, T ±18 N·m.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "drivers/can/ak_mit_codec.hpp"
#include "tests/unit/can/golden.hpp"

namespace hesa::can {
namespace {

using test::frame_is;

AkMitRanges ak80_9() { return AkMitRanges{}; }

TEST(AkMitCodec, ZeroTorqueCommandIsTheKnownMidScaleFrame) {
  std::uint8_t flags = 0xFF;
  const CanFrame f = encode_mit_command(1, MitCommand{}, ak80_9(), &flags);
  // p: 12.5·65535/25 = 32767.5 → 0x7FFF; v: 2047.5 → 0x7FF; Kp = Kd = 0; τ: 2047.5 → 0x7FF.
  EXPECT_TRUE(frame_is(f, CanFrame::make(0x001, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF})));
  EXPECT_EQ(flags, 0);
}

TEST(AkMitCodec, MixedCommandPacksEveryNibbleInPlace) {
  // p = 1 rad: 13.5·65535/25 = 35388.9 → 0x8A3C; v = −10: 40·4095/100 = 1638 → 0x666;
  // Kp = 100: 819 → 0x333; Kd = 1: 819 → 0x333; τ = 2: 20·4095/36 = 2275 → 0x8E3.
  const MitCommand c{1.0, -10.0, 100.0, 1.0, 2.0};
  const CanFrame f = encode_mit_command(0x02, c, ak80_9());
  EXPECT_TRUE(frame_is(f, CanFrame::make(0x002, {0x8A, 0x3C, 0x66, 0x63, 0x33, 0x33, 0x38, 0xE3})));
}

TEST(AkMitCodec, PureTorqueValues) {
  MitCommand c;
  c.torque_nm = 5.0;  // 23·113.75 = 2616.25 → 0xA38
  EXPECT_TRUE(frame_is(encode_mit_command(1, c, ak80_9()),
                       CanFrame::make(1, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x0A, 0x38})));
  c.torque_nm = -5.0;  // 13·113.75 = 1478.75 → 0x5C6
  EXPECT_TRUE(frame_is(encode_mit_command(1, c, ak80_9()),
                       CanFrame::make(1, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x05, 0xC6})));
}

TEST(AkMitCodec, EdgeValuesMapToFullScale) {
  std::uint8_t flags = 0xFF;
  const MitCommand top{12.5, 50.0, 500.0, 5.0, 18.0};
  EXPECT_TRUE(frame_is(encode_mit_command(1, top, ak80_9(), &flags),
                       CanFrame::make(1, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF})));
  EXPECT_EQ(flags, 0) << "exactly the range end is not a clamp";
  const MitCommand bottom{-12.5, -50.0, 0.0, 0.0, -18.0};
  EXPECT_TRUE(frame_is(encode_mit_command(1, bottom, ak80_9(), &flags),
                       CanFrame::make(1, {0, 0, 0, 0, 0, 0, 0, 0})));
  EXPECT_EQ(flags, 0);
}

TEST(AkMitCodec, ClampsBeforePackingAndSaysWhich) {
  std::uint8_t flags = 0;
  MitCommand c;
  c.torque_nm = 100.0;
  EXPECT_TRUE(frame_is(encode_mit_command(1, c, ak80_9(), &flags),
                       CanFrame::make(1, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x0F, 0xFF})));
  EXPECT_EQ(flags, kAkClampedTorque);
  c = MitCommand{-20.0, 80.0, -1.0, 9.0, -19.0};
  EXPECT_TRUE(frame_is(encode_mit_command(1, c, ak80_9(), &flags),
                       CanFrame::make(1, {0x00, 0x00, 0xFF, 0xF0, 0x00, 0xFF, 0xF0, 0x00})));
  EXPECT_EQ(flags, kAkClampedPosition | kAkClampedVelocity | kAkClampedKp | kAkClampedKd |
                       kAkClampedTorque);
}

TEST(AkMitCodec, S3_NonFiniteFieldBecomesZeroTorqueFrame) {
  const CanFrame zero = CanFrame::make(1, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF});
  for (double bad : {std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    std::uint8_t flags = 0;
    MitCommand c{0.0, 0.0, 0.0, 0.0, bad};
    EXPECT_TRUE(frame_is(encode_mit_command(1, c, ak80_9(), &flags), zero));
    EXPECT_TRUE(flags & kAkNonFinite);
    c = MitCommand{0.0, 0.0, bad, 0.0, 10.0};  // a bad gain also drops the torque
    EXPECT_TRUE(frame_is(encode_mit_command(1, c, ak80_9(), &flags), zero));
    EXPECT_TRUE(flags & kAkNonFinite);
  }
}

TEST(AkMitCodec, OtherModelTableScalesTorqueDifferently) {
  AkMitRanges ak10_9;
  ak10_9.torque_min_nm = -65.0;
  ak10_9.torque_max_nm = 65.0;
  MitCommand c;
  c.torque_nm = 13.0;  // (13 + 65)·4095/130 = 2457 → 0x999
  EXPECT_TRUE(frame_is(encode_mit_command(3, c, ak10_9),
                       CanFrame::make(3, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x09, 0x99})));
}

TEST(AkMitCodec, SpecialFrames) {
  EXPECT_TRUE(frame_is(encode_ak_special(5, AkSpecial::kEnterMotorMode),
                       CanFrame::make(5, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC})));
  EXPECT_TRUE(frame_is(encode_ak_special(5, AkSpecial::kExitMotorMode),
                       CanFrame::make(5, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD})));
  EXPECT_TRUE(frame_is(encode_ak_special(5, AkSpecial::kSetZero),
                       CanFrame::make(5, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE})));
  AkSpecial which{};
  EXPECT_TRUE(decode_ak_special(CanFrame::make(5, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD}),
                                which));
  EXPECT_EQ(which, AkSpecial::kExitMotorMode);
  EXPECT_FALSE(decode_ak_special(CanFrame::make(5, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}),
                                 which));
  EXPECT_FALSE(decode_ak_special(CanFrame::make(5, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}),
                                 which));
}

TEST(AkMitCodec, CommandDecodesBackForEmulators) {
  MitCommand out;
  ASSERT_EQ(decode_mit_command(CanFrame::make(2, {0x8A, 0x3C, 0x66, 0x63, 0x33, 0x33, 0x38, 0xE3}),
                               ak80_9(), out),
            Reject::kNone);
  EXPECT_NEAR(out.position_rad, 35388.0 * 25.0 / 65535.0 - 12.5, 1e-12);
  EXPECT_DOUBLE_EQ(out.velocity_rad_s, -10.0);
  EXPECT_DOUBLE_EQ(out.kp_nm_rad, 100.0);
  EXPECT_DOUBLE_EQ(out.kd_nm_s_rad, 1.0);
  EXPECT_DOUBLE_EQ(out.torque_nm, 2.0);
  EXPECT_EQ(decode_mit_command(CanFrame::make(2, {1, 2, 3}), ak80_9(), out), Reject::kWrongLength);
}

TEST(AkMitCodec, ReplyUnpacksEveryField) {
  // id 0x000 (master id), motor 1, p = 0x8000, v = 0x800, τ = 0x800, temp raw 0x28, error 0.
  const CanFrame f = CanFrame::make(0x000, {0x01, 0x80, 0x00, 0x80, 0x08, 0x00, 0x28, 0x00});
  MitReply r;
  ASSERT_EQ(decode_mit_reply(f, {0x000, 1}, ak80_9(), r), Reject::kNone);
  EXPECT_EQ(r.motor_id, 1);
  EXPECT_DOUBLE_EQ(r.position_rad, 32768.0 * 25.0 / 65535.0 - 12.5);
  EXPECT_DOUBLE_EQ(r.velocity_rad_s, 2048.0 * 100.0 / 4095.0 - 50.0);
  EXPECT_DOUBLE_EQ(r.torque_nm, 2048.0 * 36.0 / 4095.0 - 18.0);
  EXPECT_EQ(r.temperature_raw, 0x28);
  EXPECT_EQ(r.error_code, 0);
}

TEST(AkMitCodec, ReplyEdgeValuesAndErrorCode) {
  MitReply r;
  ASSERT_EQ(decode_mit_reply(CanFrame::make(0, {0x01, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0x02}),
                             {0, 1}, ak80_9(), r),
            Reject::kNone);
  EXPECT_DOUBLE_EQ(r.position_rad, 12.5);
  EXPECT_DOUBLE_EQ(r.velocity_rad_s, 50.0);
  EXPECT_DOUBLE_EQ(r.torque_nm, 18.0);
  EXPECT_EQ(r.error_code, 2);  // over-current
  ASSERT_EQ(decode_mit_reply(CanFrame::make(0, {0x01, 0, 0, 0, 0, 0, 0, 0x06}), {0, 1}, ak80_9(), r),
            Reject::kNone);
  EXPECT_DOUBLE_EQ(r.position_rad, -12.5);
  EXPECT_DOUBLE_EQ(r.velocity_rad_s, -50.0);
  EXPECT_DOUBLE_EQ(r.torque_nm, -18.0);
  EXPECT_EQ(r.error_code, 6);
}

TEST(AkMitCodec, S29_BadRepliesAreRejectedAndLeaveOutputUntouched) {
  const AkReplyExpectation expect{0x000, 1};
  MitReply r;
  r.position_rad = 42.0;
  const CanFrame good = CanFrame::make(0x000, {0x01, 0x80, 0x00, 0x80, 0x08, 0x00, 0x28, 0x00});
  CanFrame f = good;
  f.length = 7;
  EXPECT_EQ(decode_mit_reply(f, expect, ak80_9(), r), Reject::kWrongLength);
  f = good;
  f.length = 6;
  EXPECT_EQ(decode_mit_reply(f, expect, ak80_9(), r), Reject::kWrongLength);
  f = good;
  f.id = 0x001;
  EXPECT_EQ(decode_mit_reply(f, expect, ak80_9(), r), Reject::kUnknownId);
  f = good;
  f.data[0] = 0x02;  // another motor answering on the shared reply id
  EXPECT_EQ(decode_mit_reply(f, expect, ak80_9(), r), Reject::kWrongNode);
  f = good;
  f.data[7] = 0x07;  // no such error code
  EXPECT_EQ(decode_mit_reply(f, expect, ak80_9(), r), Reject::kOutOfRange);
  f = good;
  f.remote = true;
  EXPECT_EQ(decode_mit_reply(f, expect, ak80_9(), r), Reject::kBadFlags);
  f = good;
  f.error = true;
  EXPECT_EQ(decode_mit_reply(f, expect, ak80_9(), r), Reject::kBadFlags);
  f = good;
  f.extended = true;
  EXPECT_EQ(decode_mit_reply(f, expect, ak80_9(), r), Reject::kBadFlags);
  EXPECT_EQ(r.position_rad, 42.0);
}

TEST(AkMitCodec, ReplyEncodeIsTheInverseOfDecode) {
  MitReply m;
  m.motor_id = 1;
  m.position_rad = 0.0;
  m.velocity_rad_s = 0.0;
  m.torque_nm = 0.0;
  m.temperature_raw = 65;
  m.error_code = 1;
  EXPECT_TRUE(frame_is(encode_mit_reply(0x000, m, ak80_9()),
                       CanFrame::make(0x000, {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x41, 0x01})));
  for (double p = -12.0; p <= 12.0; p += 0.37) {
    m.position_rad = p;
    m.velocity_rad_s = p * 3.0;
    m.torque_nm = p;
    MitReply back;
    ASSERT_EQ(decode_mit_reply(encode_mit_reply(0, m, ak80_9()), {0, 1}, ak80_9(), back),
              Reject::kNone);
    EXPECT_NEAR(back.position_rad, p, 25.0 / 65535.0);
    EXPECT_NEAR(back.velocity_rad_s, p * 3.0, 100.0 / 4095.0);
    EXPECT_NEAR(back.torque_nm, p, 36.0 / 4095.0);
  }
}

TEST(AkMitCodec, LinearFixedPointIsMonotonicAndBounded) {
  std::uint32_t prev = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double x = -20.0 + 40.0 * i / 1000.0;
    const std::uint32_t u = pack_linear(x, -18.0, 18.0, 12);
    EXPECT_LE(u, 4095u);
    EXPECT_GE(u, prev);
    prev = u;
  }
  EXPECT_EQ(pack_linear(std::numeric_limits<double>::quiet_NaN(), -1.0, 1.0, 12), 0u);
}

}  // namespace
}  // namespace hesa::can
