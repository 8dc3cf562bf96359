/* Fuzz target: the YAML loader (jt_cfg_parse, src/core/config.c) on arbitrary text, then a walk of
 * the tree it built (kinds, keys, scalars, locations), its canonical hash and a merge of the
 * document over itself, which copies every node. */
#include "fuzz_util.h"

#include "jettison/config.h"

#include <string.h>

static size_t walk(const jt_cfg_node *n, int depth)
{
    size_t sum = (size_t)jt_cfg_node_line(n) + (size_t)jt_cfg_node_column(n);
    sum += strlen(jt_cfg_node_field(n));
    if (jt_cfg_node_kind(n) == JT_CFG_SCALAR) {
        return sum + strlen(jt_cfg_node_scalar(n));
    }
    if (depth > 64) {
        return sum;
    }
    for (int i = 0; i < jt_cfg_size(n); i++) {
        const char *key = jt_cfg_key_at(n, i);
        sum += key != NULL ? strlen(key) : 0;
        sum += walk(jt_cfg_at(n, i), depth + 1);
    }
    return sum;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    jt_cfg *cfg = NULL;
    jt_error err;
    jt_status st = jt_cfg_parse((const char *)data, size, "fuzz.yaml", &cfg, &err);
    fz_check(st, &err);
    if (st == JT_OK) {
        const jt_cfg_node *root = jt_cfg_root(cfg);
        volatile size_t sink = walk(root, 0);
        (void)sink;
        char hex[65];
        jt_cfg_node_hash(root, hex);
        jt_cfg *merged = NULL;
        if (jt_cfg_node_kind(root) == JT_CFG_MAP) {
            st = jt_cfg_merge(cfg, root, NULL, &merged, &err);
            fz_check(st, &err);
        }
        jt_cfg_destroy(merged);
    }
    jt_cfg_destroy(cfg);
    return 0;
}
