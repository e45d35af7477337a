/* Helpers shared by the C ABI tests (C99): substring test, temporary paths, whole-file reads. */
#ifndef VIC_CAPI_TEST_UTIL_H
#define VIC_CAPI_TEST_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
