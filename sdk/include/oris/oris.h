/* The oris C API (C99, compiles with -std=c99 -pedantic): load a performance clip (.glb), read what it
 * holds, and play one of its nodes into the caller's vertex buffers; a thin layer over the C++ runtime
 * (oris_runtime, oris_runtime_gltf). Units: metres, seconds; frames are capture frame numbers.
 * Errors: a function that can fail returns an oris_status (ORIS_OK, 0), changes nothing through its
 * pointers on failure and sets the calling thread's oris_last_error(); no C++ exception crosses it.
 * Threads: a clip is immutable and may be shared by any number of players on any threads; a player is
 * used by one thread at a time. Memory: the caller owns every buffer it passes; the two handles are
 * released with their _destroy calls. Details: the conventions below.
 */
#ifndef ORIS_ORIS_H
#define ORIS_ORIS_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum oris_status {
  ORIS_OK = 0,
  ORIS_ERROR_INVALID_ARGUMENT = 1, /* a NULL handle or pointer, a bad stride, a non-finite time, ... */
  ORIS_ERROR_IO = 2,               /* the file cannot be opened or read */
  ORIS_ERROR_BAD_FILE = 3,         /* the bytes are not a valid oris clip */
  ORIS_ERROR_NOT_FOUND = 4,        /* no node / target of that name, an index out of range */
  ORIS_ERROR_BUFFER_TOO_SMALL = 5, /* an output buffer's capacity is below what is needed */
  ORIS_ERROR_OUT_OF_MEMORY = 6,
  ORIS_ERROR_INTERNAL = 7          /* a bug in oris: please report it with oris_last_error() */
} oris_status;

typedef struct oris_clip oris_clip;     /* immutable playback data of one clip */
typedef struct oris_player oris_player; /* one node of a clip, its overrides and scratch */

/* "MAJOR.MINOR.PATCH" of the library linked in. */
const char* oris_version(void);
/* "ORIS_OK", "ORIS_ERROR_IO", ...; "unknown" for a value outside the enum. */
const char* oris_status_name(oris_status status);
/* The calling thread's last error message ("" when the last call succeeded). Never NULL. */
const char* oris_last_error(void);

/* Conventions:
 *  - oris_last_error() is per thread: the message of the last failed oris_ call on the calling thread
 *    (the file and field for a bad clip), "" after a successful one. It stays valid until the next oris_
 *    call on that thread.
 *  - Memory: the library never returns memory the caller must free except the two handles, released
 *    with oris_clip_destroy and oris_player_destroy (both accept NULL). Strings returned as const char*
 *    (version, status names, the last error) belong to the library. A player keeps its clip alive:
 *    destroying the clip handle while players exist is allowed.
 *  - Names are copied out NUL-terminated: oris_clip_get_node_name(clip, i, NULL, 0, &length) returns
 *    ORIS_OK with the length (without the NUL) so the caller can size the buffer; a buffer shorter
 *    than length + 1 gives ORIS_ERROR_BUFFER_TOO_SMALL (and still sets *out_length, the one output
 *    a failure writes).
 *  - Overrides are set through the structured calls below (one override at a time); the overrides
 *    JSON file (spec/formats.md) is read by the importer, not by this library.
 *  - Vertex buffers: #V elements of 3 floats (x y z), element i at byte i x byte_stride from the
 *    start (0 means tightly packed: 12). The base must be float-aligned and the stride a multiple of
 *    4, at least 12. capacity_bytes is the size of the buffer: at least (#V - 1) x stride + 12.
 */

/* ---- clips ---------------------------------------------------------------------------------- */

/* Loads a clip .glb from a file (ORIS_ERROR_IO when it cannot be read, ORIS_ERROR_BAD_FILE when it is
 * not a valid clip) or from `size` bytes in memory (copied; `bytes` may be freed afterwards). */
oris_status oris_clip_load_file(const char* path, oris_clip** out_clip);
oris_status oris_clip_load_memory(const void* bytes, size_t size, oris_clip** out_clip);
void oris_clip_destroy(oris_clip* clip);

typedef struct oris_clip_info {
  double fps;                /* samples per second */
  int32_t time_origin_frame; /* capture frame at time 0 */
  int32_t start_frame;       /* capture frame of the first sample */
  int32_t last_frame;        /* capture frame of the last sample */
  int32_t frame_count;       /* samples */
  double start_time_s;       /* time of the first sample: (start_frame - time_origin_frame) / fps */
  double end_time_s;         /* time of the last sample */
  uint32_t node_count;       /* nodes ("actor", ...) */
} oris_clip_info;

typedef struct oris_node_info {
  uint32_t vertex_count;            /* #V */
  uint32_t triangle_count;          /* #F */
  uint32_t target_count;            /* #T, the rig's blendshapes */
  uint32_t corrective_vertex_count; /* #C, 0 when the node has no exact correctives */
} oris_node_info;

oris_status oris_clip_get_info(const oris_clip* clip, oris_clip_info* out_info);
/* Node `node` (0 .. node_count - 1). */
oris_status oris_clip_get_node_info(const oris_clip* clip, uint32_t node, oris_node_info* out_info);
oris_status oris_clip_find_node(const oris_clip* clip, const char* name, uint32_t* out_node);
/* The node's name into buffer[0 .. capacity); buffer may be NULL when capacity is 0. out_length
 * (may be NULL) receives the length without the NUL. */
oris_status oris_clip_get_node_name(const oris_clip* clip, uint32_t node, char* buffer, size_t capacity,
                                    size_t* out_length);
/* Target `target` (0 .. target_count - 1) of node `node`: its name, as oris_clip_get_node_name. */
oris_status oris_clip_get_target_name(const oris_clip* clip, uint32_t node, uint32_t target, char* buffer,
                                      size_t capacity, size_t* out_length);
/* The node's #F x 3 vertex indices (counter-clockwise) into out_indices; capacity in indices, at
 * least 3 x #F. */
oris_status oris_clip_copy_triangles(const oris_clip* clip, uint32_t node, uint32_t* out_indices,
                                     size_t capacity);
/* The node's neutral positions (#V x 3, metres) into a vertex buffer (see the conventions). */
oris_status oris_clip_copy_neutral_positions(const oris_clip* clip, uint32_t node, float* positions,
                                             size_t byte_stride, size_t capacity_bytes);

/* ---- players -------------------------------------------------------------------------------- */

/* A player on the node called `node_name` ("actor"); ORIS_ERROR_NOT_FOUND when the clip has none.
 * Allocates everything a frame needs here: evaluating allocates nothing. */
oris_status oris_player_create(const oris_clip* clip, const char* node_name, oris_player** out_player);
void oris_player_destroy(oris_player* player);

/* The node's mesh at `time_s` (seconds, finite; clamped to the clip's [start_time_s, end_time_s]):
 * positions into one vertex buffer and, unless `normals` is NULL, unit normals into another (they
 * must not overlap). Strides and capacities as in the conventions. */
oris_status oris_player_evaluate(oris_player* player, double time_s, float* positions, size_t positions_byte_stride,
                                 size_t positions_capacity_bytes, float* normals, size_t normals_byte_stride,
                                 size_t normals_capacity_bytes);
/* The #T weights of the last evaluate (after overrides; zeros before the first) into out_weights;
 * capacity in floats, at least #T. */
oris_status oris_player_copy_weights(const oris_player* player, float* out_weights, size_t capacity);

/* Exact correctives on (nonzero, the default) or off. */
oris_status oris_player_set_correctives_enabled(oris_player* player, int enabled);
/* Scales the correctives: amount in [0, 1] (the overrides' corrective_amount; 1 by default). */
oris_status oris_player_set_corrective_amount(oris_player* player, double amount);

/* ---- overrides (spec/formats.md "Animator overrides", runtime/compiled_overrides.h) ----------- */

typedef enum oris_override_mode {
  ORIS_OVERRIDE_REPLACE = 0, /* w' = lerp(w, value, a) */
  ORIS_OVERRIDE_ADD = 1,     /* w' = w + a value */
  ORIS_OVERRIDE_MULTIPLY = 2,/* w' = lerp(w, w value, a) */
  ORIS_OVERRIDE_MUTE = 3     /* w' = lerp(w, 0, a) */
} oris_override_mode;

typedef struct oris_weight_override {
  const char* target;      /* a target (blendshape) name of the player's node */
  oris_override_mode mode;
  double value;            /* replacement, addend or factor; unused by mute */
  double amount;           /* a before the fade ramp, finite (1: full) */
  int32_t has_frames;      /* 0: the whole clip; else [first_frame, last_frame] */
  int32_t first_frame;     /* capture frames, inclusive, first_frame <= last_frame */
  int32_t last_frame;
  int32_t fade_in;         /* frames, >= 0 */
  int32_t fade_out;        /* frames, >= 0 */
} oris_weight_override;

/* The override with the defaults: mode replace, value 0, amount 1, whole clip, no fades. */
oris_weight_override oris_weight_override_default(const char* target);

/* Appends an override after the ones already set (each acts on the weight the ones before it left).
 * ORIS_ERROR_NOT_FOUND for an unknown target, ORIS_ERROR_INVALID_ARGUMENT for a bad mode or value;
 * on failure the player keeps its previous overrides. */
oris_status oris_player_add_weight_override(oris_player* player, const oris_weight_override* override_);
/* Removes every weight override (the corrective amount stays). */
oris_status oris_player_clear_overrides(oris_player* player);
/* How many weight overrides are set. */
oris_status oris_player_get_override_count(const oris_player* player, uint32_t* out_count);

#ifdef __cplusplus
}
#endif

#endif /* ORIS_ORIS_H */
