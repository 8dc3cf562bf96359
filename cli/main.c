#include "jettison/core.h"
#include <stdio.h>
int main(void) { printf("jettison %s\n", jt_version()); return 0; }
