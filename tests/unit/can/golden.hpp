// Helpers for golden-frame tests: a frame is written out byte by byte from the protocol text.
#pragma once

#include <gtest/gtest.h>

#include "drivers/can/can_frame.hpp"

namespace hesa::can::test {

inline ::testing::AssertionResult frame_is(const CanFrame& actual, const CanFrame& expected) {
  if (actual == expected) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got " << to_string(actual) << ", expected "
                                       << to_string(expected);
}

}  // namespace hesa::can::test
