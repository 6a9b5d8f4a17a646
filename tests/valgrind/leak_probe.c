/* A program with one known defect of each kind memcheck must catch, so the valgrind
 * label's harness (tests/valgrind/flows.sh) is shown to fail when a flow leaks:
 * 4096 bytes definitely lost and one branch on an uninitialised value. */
#include <stdio.h>
#include <stdlib.h>

int main(void)
{
    volatile char *lost = malloc(4096);
    if (!lost)
        return 1;
    lost[0] = 1;
    int *unset = malloc(sizeof *unset);
    if (!unset)
        return 1;
    if (*unset == 42) /* read before any write */
        puts("the uninitialised word happened to be 42");
    free(unset);
    lost = NULL;
    return 0;
}
