/* engine_minimal: load a clip, print what it holds, play its "actor" node and bake one frame into a
 * caller-owned interleaved vertex buffer (position + normal, 24 bytes a vertex), written as an OBJ.
 *
 *   engine_minimal CLIP.glb FRAME OUT.obj
 *
 * FRAME is a capture frame number (the clip's first is start_frame). Exit 0 on success, 1 on an oris
 * error (printed with oris_last_error()), 2 on bad usage. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "oris/oris.h"

typedef struct vertex {
  float position[3]; /* metres */
  float normal[3];   /* unit */
} vertex;

static int report(const char* what, oris_status status) {
  fprintf(stderr, "engine_minimal: %s: %s: %s\n", what, oris_status_name(status), oris_last_error());
  return 1;
}

int main(int argc, char** argv) {
  oris_clip* clip = NULL;
  oris_player* player = NULL;
  oris_clip_info info;
  oris_node_info actor;
  uint32_t node = 0, i = 0;
  vertex* vertices = NULL;
  uint32_t* triangles = NULL;
  char name[256], temporary[4096];
  FILE* out = NULL;
  int frame = 0, result = 1, written = 0;
  oris_status s;

  if (argc != 4) {
    fprintf(stderr, "usage: engine_minimal CLIP.glb FRAME OUT.obj\n");
    return 2;
  }
  frame = atoi(argv[2]);
  printf("oris %s\n", oris_version());

  if ((s = oris_clip_load_file(argv[1], &clip)) != ORIS_OK) return report("load", s);
  if ((s = oris_clip_get_info(clip, &info)) != ORIS_OK) {
    result = report("info", s);
    goto done;
  }
  printf("clip: %.3f fps, frames %d..%d (%d samples), %u node(s)\n", info.fps, (int)info.start_frame,
         (int)info.last_frame, (int)info.frame_count, (unsigned)info.node_count);
  for (node = 0; node < info.node_count; ++node) {
    oris_node_info n;
    if ((s = oris_clip_get_node_name(clip, node, name, sizeof name, NULL)) != ORIS_OK ||
        (s = oris_clip_get_node_info(clip, node, &n)) != ORIS_OK) {
      result = report("node", s);
      goto done;
    }
    printf("node %u %s: %u vertices, %u triangles, %u targets, %u corrective vertices\n", (unsigned)node, name,
           (unsigned)n.vertex_count, (unsigned)n.triangle_count, (unsigned)n.target_count,
           (unsigned)n.corrective_vertex_count);
  }

  if ((s = oris_clip_find_node(clip, "actor", &node)) != ORIS_OK ||
      (s = oris_clip_get_node_info(clip, node, &actor)) != ORIS_OK) {
    result = report("actor", s);
    goto done;
  }
  for (i = 0; i < actor.target_count && i < 3; ++i) {
    if ((s = oris_clip_get_target_name(clip, node, i, name, sizeof name, NULL)) != ORIS_OK) {
      result = report("target name", s);
      goto done;
    }
    printf("target %u: %s\n", (unsigned)i, name);
  }

  /* The engine's buffers: an interleaved vertex array and an index array. */
  vertices = (vertex*)malloc(sizeof(vertex) * actor.vertex_count);
  triangles = (uint32_t*)malloc(sizeof(uint32_t) * 3 * (actor.triangle_count ? actor.triangle_count : 1));
  if (vertices == NULL || triangles == NULL) {
    fprintf(stderr, "engine_minimal: out of memory\n");
    goto done;
  }
  if ((s = oris_clip_copy_triangles(clip, node, triangles, 3 * (size_t)actor.triangle_count)) != ORIS_OK) {
    result = report("triangles", s);
    goto done;
  }
  if ((s = oris_player_create(clip, "actor", &player)) != ORIS_OK) {
    result = report("player", s);
    goto done;
  }
  /* Capture frame -> seconds: frame f plays at (f - time_origin_frame) / fps. */
  if ((s = oris_player_evaluate(player, (frame - info.time_origin_frame) / info.fps, vertices[0].position,
                                sizeof(vertex), sizeof(vertex) * actor.vertex_count, vertices[0].normal,
                                sizeof(vertex), sizeof(vertex) * actor.vertex_count - 3 * sizeof(float))) != ORIS_OK) {
    result = report("evaluate", s);
    goto done;
  }

  /* Written beside the destination, then renamed: a failed run leaves no partial OBJ. */
  if (strlen(argv[3]) + 5 > sizeof temporary) {
    fprintf(stderr, "engine_minimal: %s: path too long\n", argv[3]);
    goto done;
  }
  strcpy(temporary, argv[3]);
  strcat(temporary, ".tmp");
  out = fopen(temporary, "w");
  if (out == NULL) {
    fprintf(stderr, "engine_minimal: %s: cannot open for writing\n", temporary);
    goto done;
  }
  fprintf(out, "# oris engine_minimal: node actor, capture frame %d, metres\n", frame);
  for (i = 0; i < actor.vertex_count; ++i)
    fprintf(out, "v %.9g %.9g %.9g\n", vertices[i].position[0], vertices[i].position[1], vertices[i].position[2]);
  for (i = 0; i < actor.vertex_count; ++i)
    fprintf(out, "vn %.9g %.9g %.9g\n", vertices[i].normal[0], vertices[i].normal[1], vertices[i].normal[2]);
  for (i = 0; i < actor.triangle_count; ++i)
    fprintf(out, "f %u//%u %u//%u %u//%u\n", (unsigned)triangles[3 * i] + 1, (unsigned)triangles[3 * i] + 1,
            (unsigned)triangles[3 * i + 1] + 1, (unsigned)triangles[3 * i + 1] + 1, (unsigned)triangles[3 * i + 2] + 1,
            (unsigned)triangles[3 * i + 2] + 1);
  written = !ferror(out);
  if (fclose(out) != 0 || !written || rename(temporary, argv[3]) != 0) {
    fprintf(stderr, "engine_minimal: %s: write failed\n", argv[3]);
    remove(temporary);
    goto done;
  }
  printf("baked frame %d: %u vertices to %s\n", frame, (unsigned)actor.vertex_count, argv[3]);
  result = 0;

done:
  oris_player_destroy(player);
  oris_clip_destroy(clip);
  free(triangles);
  free(vertices);
  return result;
}
