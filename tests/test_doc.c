/* Tests of the reports' writer (support/doc.c): the HTML is the Markdown
 * rendered by cmark-gfm, so every table is a table (a '|' in a cell
 * included), and the figures' SVGs, inlined, each keep their ids to
 * themselves -- PLplot's all define glyph0-1, ..., and in a browser every
 * figure after the first showed the first one's glyphs. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <plplot.h>

#include "doc.h"
#include "plot.h"
#include "walkbench/report.h"

/* What PLplot's cairo driver writes: glyphs as symbols, used by reference,
 * and a clip path. */
static const char SVG[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"10pt\" "
    "height=\"10pt\" viewBox=\"0 0 10 10\" version=\"1.1\">\n<defs>\n<g>\n"
    "<symbol overflow=\"visible\" id=\"glyph0-1\">\n<path d=\"M 1 1 L 2 2 Z\"/>\n</symbol>\n</g>\n"
    "<clipPath id=\"clip1\">\n  <path d=\"M 0 0 L 10 0 L 10 10 Z\"/>\n</clipPath>\n</defs>\n"
    "<g clip-path=\"url(#clip1)\"><use xlink:href=\"#glyph0-1\" x=\"1\" y=\"2\"/></g>\n</svg>\n";

static int count(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = s; (p = strstr(p, what)); p += strlen(what)) n++;
    return n;
}

static void html_renders_tables_and_separate_figures(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_doc_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[1100];
    wb_error err = {{0}};
    for (int i = 0; i < 2; ++i) {
        snprintf(path, sizeof path, "%s/fig%d.svg", dir, i);
        assert_int_equal(wb_write_text(path, SVG, &err), WB_OK);
    }
    wb_doc d;
    wb_doc_begin(&d, "a <test> & more", "tr.good{color:green}");
    wb_doc_heading(&d, 1, "The %s", "title");
    wb_doc_para(&d, "Some **bold**, *italic* and `code`; a < b & c.");
    static const char *const head[] = {"claim", "|f| [N]", "empty"};
    wb_doc_table(&d, 3, head);
    const char *r1[] = {"1. the multiplier", "|0.4065+0.2734i| = 0.49", ""};
    const char *r2[] = {"2. `a|b`", "two\nlines", "x"};
    wb_doc_row(&d, "good", r1);
    wb_doc_row(&d, NULL, r2);
    wb_doc_table_end(&d);
    wb_doc_figure(&d, dir, "fig0", "The first figure");
    wb_doc_figure(&d, dir, "fig1", "The second figure");
    wb_doc_figure(&d, dir, "missing", "A figure whose SVG is missing");
    assert_int_equal(wb_doc_write(&d, dir, "doc", &err), WB_OK);

    snprintf(path, sizeof path, "%s/doc.md", dir);
    char *md = wb_read_file(path, NULL);
    assert_non_null(md);
    assert_non_null(strstr(md, "| 1. the multiplier | \\|0.4065+0.2734i\\| = 0.49 | |\n"));
    assert_non_null(strstr(md, "| 2. `a\\|b` | two lines | x |\n"));
    assert_non_null(strstr(md, "![fig1](fig1.png)"));
    free(md);

    snprintf(path, sizeof path, "%s/doc.html", dir);
    assert_html_renders(path);
    char *html = wb_read_file(path, NULL);
    assert_non_null(html);
    assert_non_null(strstr(html, "<title>a &lt;test&gt; &amp; more</title>"));
    assert_non_null(strstr(html, "tr.good{color:green}"));
    assert_non_null(strstr(html, "<h1>The title</h1>"));
    assert_non_null(strstr(html, "<strong>bold</strong>, <em>italic</em> and <code>code</code>; a &lt; b &amp; c."));
    /* one table, its head and two rows, the pipes text, the class on its row */
    assert_int_equal(count(html, "<table>"), 1);
    assert_int_equal(count(html, "<th>"), 3);
    assert_int_equal(count(html, "<td>"), 6);
    assert_int_equal(count(html, "<td></td>"), 1);
    assert_non_null(strstr(html, "<th>|f| [N]</th>"));
    assert_non_null(strstr(html, "<tr class=\"good\">\n<td>1. the multiplier</td>\n<td>|0.4065+0.2734i| = 0.49</td>"));
    assert_non_null(strstr(html, "<code>a|b</code>"));
    /* each SVG inline in its own namespace, the missing one by reference */
    assert_int_equal(count(html, "<svg"), 2);
    assert_null(strstr(html, "<?xml"));
    assert_non_null(strstr(html, "id=\"f1-glyph0-1\""));
    assert_non_null(strstr(html, "id=\"f2-glyph0-1\""));
    assert_non_null(strstr(html, "xlink:href=\"#f2-glyph0-1\""));
    assert_non_null(strstr(html, "clip-path=\"url(#f2-clip1)\""));
    assert_non_null(strstr(html, "<img src=\"missing.png\""));
    free(html);

    /* and a checker that sees what it is for */
    char why[300];
    assert_int_equal(html_problems("<svg><g id=\"a\"/></svg><svg><g id=\"a\"/></svg>", why, sizeof why), 1);
    assert_non_null(strstr(why, "\"a\""));
    assert_int_equal(html_problems("<use xlink:href=\"#b\"/>", why, sizeof why), 1);
    assert_int_equal(html_problems("<p>x</p>\n| a | b |\n", why, sizeof why), 1);
    assert_int_equal(html_problems("<pre><code>| a | b |\n</code></pre>\n", why, sizeof why), 0);

    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* What cairo writes for PLplot's lines: an element a line of text, each
 * a segment or a few.  Inlined, a run of stroked paths of one style and
 * transform is one path (the bench's figures were 23 MB of such runs): the
 * same subpaths, their numbers to 0.01 and no L that an L or M before
 * implies; a fill, another style or a run broken by another element is
 * left as it was. */
#define PATH(style, d) "<path style=\"" style "\" d=\"" d "\" transform=\"matrix(1,0,0,-1,0,10)\"/>\n"
#define BLACK "fill:none;stroke-width:1;stroke:rgb(0%,0%,0%);"
static const char LINES[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10pt\" height=\"10pt\" viewBox=\"0 0 10 10\">\n"
    PATH(BLACK, "M 1.123456 2.5 L 3.000001 4.204999 ")
    PATH(BLACK, "M 5 6 L 7 8 L 9 10 ")
    PATH("fill:none;stroke-width:2;stroke:rgb(0%,0%,0%);", "M 0 0 L 1 1 ")
    PATH("fill-rule:nonzero;fill:rgb(0%,0%,0%);", "M 0.123456 0 L 1 0 L 1 1 Z ")
    PATH(BLACK, "M 11 12 L 13 14 ")
    "</svg>\n";

static void runs_of_stroked_paths_are_one_path(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_doc_runs_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[1100];
    wb_error err = {{0}};
    snprintf(path, sizeof path, "%s/lines.svg", dir);
    assert_int_equal(wb_write_text(path, LINES, &err), WB_OK);
    wb_doc d;
    wb_doc_begin(&d, "lines", NULL);
    wb_doc_figure(&d, dir, "lines", "Lines");
    assert_int_equal(wb_doc_write(&d, dir, "lines", &err), WB_OK);
    snprintf(path, sizeof path, "%s/lines.html", dir);
    assert_html_renders(path);
    char *html = wb_read_file(path, NULL);
    assert_non_null(html);
    /* five elements in, four out: the first two made one */
    assert_int_equal(count(html, "<path"), 4);
    assert_non_null(strstr(html, PATH(BLACK, " M 1.12 2.5 3 4.2 M 5 6 7 8 9 10")));
    assert_non_null(strstr(html, PATH("fill:none;stroke-width:2;stroke:rgb(0%,0%,0%);", " M 0 0 1 1")));
    assert_non_null(strstr(html, PATH("fill-rule:nonzero;fill:rgb(0%,0%,0%);", "M 0.123456 0 L 1 0 L 1 1 Z ")));
    assert_non_null(strstr(html, PATH(BLACK, " M 11 12 13 14")));
    free(html);
    remove_tree(dir);
}

/* The figures PLplot really draws: two pages, inlined, no id shared. */
static void draw(void *user)
{
    (void)user;
    PLFLT x[2] = {0, 1}, y[2] = {0, 1};
    plenv(0, 1, 0, 1, 0, 0);
    pllab("x label", "y label", "a title");
    plline(2, x, y);
}

static void plplot_figures_keep_their_glyphs(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_doc_plplot_XXXXXX";
    assert_non_null(mkdtemp(dir));
    wb_error err = {{0}};
    wb_doc d;
    wb_doc_begin(&d, "plots", NULL);
    for (int i = 0; i < 2; ++i) {
        char name[16];
        snprintf(name, sizeof name, "p%d", i);
        assert_int_equal(wb_plot_page(dir, name, 400, 300, 1, 1, draw, NULL, &err), WB_OK);
        wb_doc_figure(&d, dir, name, name);
    }
    assert_int_equal(wb_doc_write(&d, dir, "plots", &err), WB_OK);
    char path[1100];
    snprintf(path, sizeof path, "%s/plots.html", dir);
    assert_html_renders(path);
    char *html = wb_read_file(path, NULL);
    assert_non_null(strstr(html, "id=\"f1-glyph"));
    assert_non_null(strstr(html, "id=\"f2-glyph"));
    free(html);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(html_renders_tables_and_separate_figures),
        cmocka_unit_test(plplot_figures_keep_their_glyphs),
        cmocka_unit_test(runs_of_stroked_paths_are_one_path),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
