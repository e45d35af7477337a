/* A user's program against an installed libvic: the header and the library agree, and a call works. */
#include <stdio.h>
#include <string.h>

#include <vic/vic.h>

int main(void) {
  static const double params[4] = {458.654, 457.296, 367.215, 248.375};
  vic_dataset* dataset = NULL;
  size_t cameras;
  if (vic_version_number() != VIC_VERSION_NUMBER) {
    fprintf(stderr, "header %d, library %u\n", VIC_VERSION_NUMBER, vic_version_number());
    return 1;
  }
  if (vic_dataset_create(&dataset) != VIC_OK) {
    fprintf(stderr, "vic_dataset_create: %s\n", vic_last_errmsg());
    return 1;
  }
  if (vic_dataset_set_camera(dataset, 0, "cam0", VIC_CAMERA_PINHOLE, params, 4, 752, 480) != VIC_OK) {
    fprintf(stderr, "vic_dataset_set_camera: %s\n", vic_dataset_errmsg(dataset));
    vic_dataset_destroy(dataset);
    return 1;
  }
  cameras = vic_dataset_camera_count(dataset);
  vic_dataset_destroy(dataset);
  if (cameras != 1) return 1;
  printf("vic %s: ok\n", vic_version_string());
  return strcmp(vic_status_string(VIC_OK), "ok") == 0 ? 0 : 1;
}
