#pragma once
// How often the emulated CI-600A can send a frame. CI-605 manual, RS-232 chapter: menu 2202 sets the
// transmit interval in 10 ms units (0 = as fast as the A/D converter, menu 2102: 10, 15,
// 40, 100 or 200 readings/s); menus 2203/2204 set the baud rate and framing. A pty has
// no baud rate, so the emulator enforces the line rate itself: a frame of L bytes takes
// L * bits_per_char / baud seconds on the wire (start + data + parity + stop bits).
#include <string>
#include <string_view>

namespace rig::emulate {

struct Framing {
  int data_bits = 8;
  char parity = 'N';  // N, E or O
  int stop_bits = 1;
  int bits_per_char() const { return 1 + data_bits + (parity == 'N' ? 0 : 1) + stop_bits; }
  std::string to_string() const;
};

// "8N1", "7E1", "7O1", "7O2", "8E1", "8O1" (menu 2203/2204); throws otherwise.
Framing parse_framing(std::string_view s);

// 1200-115200 in the standard steps; throws otherwise.
void validate_baud(int baud);
// 10, 15, 40, 100 or 200 (menu 2102); throws otherwise.
void validate_adc_rate(int per_s);

// Seconds the line is busy sending n bytes.
double line_time_s(std::size_t bytes, int baud, const Framing& framing);

// Seconds between frames in stream mode: the transmit interval (or the A/D period when
// the interval is 0), but never shorter than the frame's time on the wire. With an
// interval shorter than the A/D period the indicator repeats the latest reading.
double frame_period_s(int interval_10ms, int adc_per_s, int baud, const Framing& framing,
                      std::size_t frame_bytes);

}  // namespace rig::emulate
