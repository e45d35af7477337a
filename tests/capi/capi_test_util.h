/* Helpers shared by the C ABI tests (C99): the CHECK macros and their counters, substring test,
 * temporary paths, whole-file reads. */
#ifndef VIC_CAPI_TEST_UTIL_H
#define VIC_CAPI_TEST_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vic/vic.h"

/* Every CHECK counts in `checks`; a failed one prints FILE:LINE and counts in `failures`. */
static int failures = 0;
static int checks = 0;

#define CHECK(cond)                                                          \
  do {                                                                       \
    ++checks;                                                                \
    if (!(cond)) {                                                           \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                            \
    }                                                                        \
  } while (0)

/* Checks that a call returns `expected`; on a mismatch prints both and the thread's message. */
#define CHECK_STATUS(call, expected)                                                           \
  do {                                                                                         \
    vic_status got_ = (call);                                                                  \
    ++checks;                                                                                  \
    if (got_ != (expected)) {                                                                  \
      fprintf(stderr, "%s:%d: %s returned %s, expected %s (message: %s)\n", __FILE__, __LINE__, \
              #call, vic_status_string(got_), vic_status_string(expected), vic_last_errmsg());  \
      ++failures;                                                                              \
    }                                                                                          \
  } while (0)

#define CHECK_OK(call) CHECK_STATUS(call, VIC_OK)

static inline int contains(const char* text, const char* part) {
  return text != NULL && part != NULL && strstr(text, part) != NULL;
}

/* The test's scratch folder, set by main(). */
static char tmp_dir[1024];

/* TMP_DIR/name in a static buffer of its own per slot (four slots, reused in turn). */
static inline const char* tmp_path(const char* name) {
  static char paths[4][1200];
  static int next = 0;
  char* path = paths[next];
  next = (next + 1) % 4;
  sprintf(path, "%s/%s", tmp_dir, name);
  return path;
}

/* The whole content of a file, malloc'ed (NULL if unreadable). */
static inline char* read_file(const char* path) {
  FILE* file = fopen(path, "rb");
  char* text;
  long size;
  if (file == NULL) return NULL;
  fseek(file, 0, SEEK_END);
  size = ftell(file);
  fseek(file, 0, SEEK_SET);
  text = (char*)malloc((size_t)size + 1);
  if (text != NULL) {
    size_t got = fread(text, 1, (size_t)size, file);
    text[got] = '\0';
  }
  fclose(file);
  return text;
}

#endif /* VIC_CAPI_TEST_UTIL_H */
