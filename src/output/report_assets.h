/* Private to src/output: the report's style sheet and scripts, embedded from
 * src/output/report/ by CMakeLists.txt (generated/jt_report_assets.c). */
#ifndef JT_REPORT_ASSETS_H
#define JT_REPORT_ASSETS_H

#include <stddef.h>

typedef struct jt_report_asset {
    const char *name; /* the file's name in the report's assets/ */
    const unsigned char *data;
    size_t size;
} jt_report_asset;

extern const jt_report_asset jt_report_assets[];
extern const int jt_report_asset_count;

#endif
