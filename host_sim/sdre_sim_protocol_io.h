/**
 * @file sdre_sim_protocol_io.h
 * @brief Test protocols written by hand (docs/protocols.md): one block a line, a keyword and
 *        NAME=VALUE fields with the unit in the name, '#' to the end of a line a comment;
 *        turned into the firmware's sdre_protocol (sdre_protocol.h).
 *
 *     sine       amplitude_m=A (frequency_hz=F | peak_velocity_m_s=V) cycles=N [ramp_cycles=R]
 *     triangle   amplitude_m=A (frequency_hz=F | peak_velocity_m_s=V) cycles=N turn_s=T
 *                [ramp_cycles=R]
 *     hold       duration_s=D
 *     move       to_m=X velocity_m_s=V [ramp_s=T]
 *     qualification D_m=D T_s=T [cycles=N]
 *
 * Defaults: ramp_cycles 1, ramp_s SDRE_SIM_PROTOCOL_DEFAULT_RAMP_S, the qualification's cycles
 * at 0.75 D SDRE_PROTOCOL_QUALIFICATION_MIN_FINAL_CYCLES. A qualification line adds the
 * SDRE_PROTOCOL_QUALIFICATION_BLOCKS blocks of sdre_protocol_qualification(). The protocol
 * starts at the position given to the parser (0 in sdre-sil: where the rig starts).
 */
#ifndef SDRE_SIM_PROTOCOL_IO_H
#define SDRE_SIM_PROTOCOL_IO_H

#include <stdbool.h>
#include <stddef.h>
#include "sdre_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A move's default time of speeding up and of slowing down (s). */
#define SDRE_SIM_PROTOCOL_DEFAULT_RAMP_S 0.25
/** Longest line of a protocol file, without its newline. */
#define SDRE_SIM_PROTOCOL_LINE_MAX 1024u
/** Largest protocol file (bytes). */
#define SDRE_SIM_PROTOCOL_FILE_MAX (1u << 20)

/**
 * @brief Parse a protocol from @p text (NUL-terminated, lines separated by '\n', "\r\n" too) and
 *        initialise @p out from @p start_position_m.
 * @param name  what messages call the text (a path; "FILE:LINE: ..." is the form).
 * @param[out] message on failure, why: "NAME:LINE: BLOCK: field 'FIELD': reason" for a field,
 *             "NAME:LINE: ..." for a line, "NAME: ..." for the whole; at most @p message_len
 *             bytes, NUL included.
 * @return true with @p out initialised; false (@p out untouched) for an unknown keyword or
 *         field, a line that is not KEYWORD NAME=VALUE..., a value that is not a number (or not
 *         a whole number where one is needed) or out of its range, a field missing or given
 *         twice, frequency_hz and peak_velocity_m_s both or neither, a triangle's turn_s longer
 *         than half its period, a line longer than SDRE_SIM_PROTOCOL_LINE_MAX, more than
 *         SDRE_PROTOCOL_MAX_BLOCKS blocks, no block at all, or a protocol that
 *         sdre_protocol_init() refuses.
 */
bool sdre_sim_protocol_parse(const char *text, const char *name, double start_position_m,
                             sdre_protocol *out, char *message, size_t message_len);

/**
 * @brief sdre_sim_protocol_parse() of the file @p path (at most SDRE_SIM_PROTOCOL_FILE_MAX
 *        bytes).
 * @return as sdre_sim_protocol_parse(); also false for a file that cannot be read or is too
 *         large.
 */
bool sdre_sim_protocol_load(const char *path, double start_position_m, sdre_protocol *out,
                            char *message, size_t message_len);

/**
 * @brief The protocol of sdre-sil's --protocol: "qualification:D=0.1,T=2[,N=10]" (D in m, T in s,
 *        N the cycles at 0.75 D) or the path of a protocol file.
 * @return as sdre_sim_protocol_load(); for the qualification form false with a message naming
 *         the parameter for an unknown, repeated, missing or bad one.
 */
bool sdre_sim_protocol_from_spec(const char *spec, double start_position_m, sdre_protocol *out,
                                 char *message, size_t message_len);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SIM_PROTOCOL_IO_H */
