/* check_html FILE...: html_problems (test_util.h) of each HTML report, for
 * the tests that are scripts (test_install.sh).  Exit status 1 if any has
 * one, naming the first. */
#include "test_util.h"

#include <stdlib.h>

int main(int argc, char **argv)
{
    int bad = 0;
    for (int i = 1; i < argc; ++i) {
        char *html = wb_read_file(argv[i], NULL);
        char why[300] = "cannot read it";
        const int n = html ? html_problems(html, why, sizeof why) : 1;
        if (n) fprintf(stderr, "%s: %d problem(s), the first: %s\n", argv[i], n, why);
        bad |= n != 0;
        free(html);
    }
    return bad;
}
