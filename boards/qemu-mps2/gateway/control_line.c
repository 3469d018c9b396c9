/* The control line's parsing and formatting, see control_line.h. */
#include "control_line.h"

#include <string.h>

#include "hycol/can/slcan.h"

/* ------------------------------------------------------------- parsing */

static bool is_digit(char c) { return c >= '0' && c <= '9'; }

/* A decimal number from line[*at] up to a ',' or the end: false when empty,
 * not decimal or beyond max. */
static bool parse_decimal(const char* line, uint32_t len, uint32_t* at, uint64_t max, uint64_t* out) {
  uint32_t i = *at;
  uint64_t v = 0;
  const uint32_t start = i;
  for (; i < len && line[i] != ','; ++i) {
    if (!is_digit(line[i]) || i - start >= 20u) return false;
    const uint64_t d = (uint64_t)(line[i] - '0');
    if (v > (max - d) / 10u) return false;
    v = v * 10u + d;
  }
  if (i == start) return false;
  *at = i;
  *out = v;
  return true;
}

static void error(cl_downstream* out, const char* why) {
  out->kind = CL_ERROR;
  out->why = why;
}

static void parse_sync(const char* line, uint32_t len, uint32_t motor_buses, cl_downstream* out) {
  uint32_t at = 1u;
  uint64_t t = 0;
  if (!parse_decimal(line, len, &at, UINT64_MAX, &t)) {
    error(out, "sync: bad time");
    return;
  }
  uint32_t counts[CL_MAX_MOTOR_BUSES] = {0u};
  for (uint32_t k = 0; k < motor_buses && k < CL_MAX_MOTOR_BUSES; ++k) {
    if (at >= len || line[at] != ',') {
      error(out, "sync: too few counts");
      return;
    }
    ++at;
    uint64_t n = 0;
    if (!parse_decimal(line, len, &at, UINT32_MAX, &n)) {
      error(out, "sync: bad count");
      return;
    }
    if (n > CL_MAX_SYNC_FRAMES) {
      error(out, "sync: count beyond bound");
      return;
    }
    counts[k] = (uint32_t)n;
  }
  if (at != len) {
    error(out, "sync: too many fields");
    return;
  }
  out->kind = CL_SYNC;
  out->time_us = t;
  for (uint32_t k = 0; k < CL_MAX_MOTOR_BUSES; ++k) out->counts[k] = counts[k];
}

void cl_parse(const char* line, uint32_t len, uint32_t motor_buses, cl_downstream* out) {
  out->why = "";
  if (len == 0u) {
    out->kind = CL_EMPTY;
    return;
  }
  switch (line[0]) {
    case 'M':
      if (len == 2u && (line[1] == '0' || line[1] == '1')) {
        out->kind = CL_SAFETY;
        out->safety = line[1] == '1';
      } else {
        error(out, "M: not M0 or M1");
      }
      return;
    case 'Y': parse_sync(line, len, motor_buses, out); return;
    case '?':
      if (len == 1u)
        out->kind = CL_HELLO;
      else
        error(out, "?: trailing characters");
      return;
    case 'Q':
    case 'X':
      if (len == 1u)
        out->kind = line[0] == 'Q' ? CL_QUIT : CL_EXIT;
      else
        error(out, "Q/X: trailing characters");
      return;
    default: break;
  }
  const int32_t r = hycol_slcan_decode(line, len, &out->frame);
  if (r == HYCOL_SLCAN_FRAME)
    out->kind = CL_FRAME;
  else if (r == HYCOL_SLCAN_REMOTE)
    error(out, "frame: remote request on the host bus");
  else if (r == HYCOL_SLCAN_COMMAND)
    error(out, "unknown line");
  else
    error(out, "frame: malformed");
}

/* ---------------------------------------------------------- formatting */

void cl_begin(cl_line* l, char letter) {
  l->len = 0u;
  l->overflow = false;
  cl_char(l, letter);
}

void cl_char(cl_line* l, char c) {
  if (l->len + 1u < CL_MAX_OUT_LINE) /* one left for the '\r' */
    l->text[l->len++] = c;
  else
    l->overflow = true;
}

void cl_str(cl_line* l, const char* s) {
  for (uint32_t i = 0; i < CL_MAX_OUT_LINE && s[i] != '\0'; ++i) cl_char(l, s[i]);
}

void cl_u64(cl_line* l, uint64_t v) {
  char digits[20];
  uint32_t n = 0;
  do {
    digits[n++] = (char)('0' + (char)(v % 10u));
    v /= 10u;
  } while (v != 0u && n < 20u);
  while (n > 0u) cl_char(l, digits[--n]);
}

static char hex_digit(uint32_t v) { return "0123456789ABCDEF"[v & 0xFu]; }

void cl_hex(cl_line* l, uint32_t v) {
  bool started = false;
  for (int32_t shift = 28; shift >= 0; shift -= 4) {
    const uint32_t d = (v >> (uint32_t)shift) & 0xFu;
    started = started || d != 0u || shift == 0;
    if (started) cl_char(l, hex_digit(d));
  }
}

void cl_float(cl_line* l, float v) {
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  for (int32_t shift = 28; shift >= 0; shift -= 4) cl_char(l, hex_digit(bits >> (uint32_t)shift));
}

void cl_end(cl_line* l) { l->text[l->len++] = '\r'; }

/* The closest pair over [first, first + count): its index within the
 * class (docs/qemu-slcan.md), distance; both fields empty when the model
 * did not run or the class has no pair. */
static void closest(cl_line* l, const hycol_gateway* gw, uint32_t first, uint32_t count) {
  cl_char(l, ',');
  if (!gw->model_evaluated || count == 0u || first + count > HYCOL_MAX_PAIRS) {
    cl_char(l, ',');
    return;
  }
  uint32_t at = first;
  for (uint32_t k = first + 1u; k < first + count; ++k)
    if (gw->data.distance[k] < gw->data.distance[at]) at = k;
  cl_u64(l, at - first);
  cl_char(l, ',');
  cl_float(l, gw->data.distance[at]);
}

void cl_format_r(cl_line* l, const hycol_gateway* gw, uint64_t t_us) {
  const hycol_model_f32* m = gw->model;
  cl_begin(l, 'R');
  cl_u64(l, t_us);
  cl_char(l, ',');
  cl_u64(l, (uint64_t)gw->state);
  cl_char(l, ',');
  if (gw->model_evaluated) cl_u64(l, gw->data.active_count);
  closest(l, gw, 0u, m->capsule_pair_count);
  closest(l, gw, m->capsule_pair_count, m->joint_space_pair_count);
  /* As the gateway sends it: none on a joint whose state is lost. */
  for (uint32_t j = 0; j < m->joint_count && j < HYCOL_MAX_JOINTS; ++j) {
    cl_char(l, ',');
    cl_float(l, gw->state_ok[j] ? gw->tau_safety[j] : 0.0f);
  }
  cl_end(l);
}

/* The fields the A and F lines start with: letter, tick, state, latched faults. */
static void cl_begin_tick(cl_line* l, char letter, const hycol_gateway* gw) {
  cl_begin(l, letter);
  cl_u64(l, gw->ticks);
  cl_char(l, ',');
  cl_u64(l, (uint64_t)gw->state);
  cl_char(l, ',');
  cl_hex(l, gw->latched);
}

void cl_format_a(cl_line* l, const hycol_gateway* gw, const uint32_t* written, uint32_t motor_buses,
                 uint64_t instructions) {
  cl_begin_tick(l, 'A', gw);
  for (uint32_t k = 0; k < motor_buses && k < CL_MAX_MOTOR_BUSES; ++k) {
    cl_char(l, ',');
    cl_u64(l, written[k]);
  }
  cl_char(l, ',');
  cl_u64(l, instructions);
  cl_end(l);
}

void cl_format_f(cl_line* l, const hycol_gateway* gw, uint32_t board_errors) {
  cl_begin_tick(l, 'F', gw);
  const uint32_t counters[4] = {gw->frames_sent, gw->frames_received, gw->frames_dropped, gw->deadline_misses};
  for (uint32_t k = 0; k < 4u; ++k) {
    cl_char(l, ',');
    cl_u64(l, counters[k]);
  }
  for (uint32_t k = 0; k < HYCOL_GW_FAULT_KINDS; ++k) {
    cl_char(l, ',');
    cl_u64(l, gw->fault_count[k]);
  }
  cl_char(l, ',');
  cl_u64(l, board_errors);
  cl_end(l);
}

void cl_format_e(cl_line* l, const char* text, bool detail_valid, uint32_t detail) {
  cl_begin(l, 'E');
  cl_str(l, text);
  if (detail_valid) {
    cl_char(l, ' ');
    cl_u64(l, detail);
  }
  cl_end(l);
}
