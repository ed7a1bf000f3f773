#include <stdio.h>
int main(void) { fprintf(stderr, "not yet implemented\n"); return 2; }
