/* oris/oris.h as a C99 translation unit (built with -std=c99 -pedantic -Werror by tests/cmake/c_api.cmake)
 * and a few calls from C, which c_api_test.cpp runs: the header is C, and the library links from C. */
#include "oris/oris.h"

#include <string.h>

int oris_c99_smoke(void);

/* 0 when the calls a C program makes first behave: a version, a NULL argument refused with a message. */
int oris_c99_smoke(void) {
  oris_clip* clip = NULL;
  oris_clip_info info;
  oris_weight_override o = oris_weight_override_default("jawOpen");
  if (oris_version() == NULL || strlen(oris_version()) == 0) return 1;
  if (oris_clip_load_file(NULL, &clip) != ORIS_ERROR_INVALID_ARGUMENT || clip != NULL) return 2;
  if (strlen(oris_last_error()) == 0) return 3;
  if (oris_clip_get_info(NULL, &info) != ORIS_ERROR_INVALID_ARGUMENT) return 4;
  if (o.mode != ORIS_OVERRIDE_REPLACE || o.amount != 1.0 || o.has_frames != 0) return 5;
  if (strcmp(oris_status_name(ORIS_ERROR_BUFFER_TOO_SMALL), "ORIS_ERROR_BUFFER_TOO_SMALL") != 0) return 6;
  oris_clip_destroy(NULL);
  oris_player_destroy(NULL);
  return 0;
}
