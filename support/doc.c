/* walkbench — reports as Markdown and HTML (doc.h). */
#include "doc.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "walkbench/report.h"

/* Appends s[0..n) to t, &, < and > escaped. */
static void escaped(wb_text *t, const char *s, size_t n)
{
    size_t i = 0;
    while (i < n) {
        size_t j = i;
        while (j < n && s[j] != '&' && s[j] != '<' && s[j] != '>') ++j;
        if (j > i) wb_tprintf(t, "%.*s", (int)(j - i), s + i);
        if (j < n) wb_tprintf(t, "%s", s[j] == '&' ? "&amp;" : s[j] == '<' ? "&lt;" : "&gt;");
        i = j + 1;
    }
}

/* Where the span opened by marker m at s[0] (after it) closes within n,
 * or NULL: its content may not be empty nor start with a space. */
static const char *closer(const char *s, size_t n, const char *m)
{
    const size_t k = strlen(m);
    if (n <= k || s[k] == ' ' || !strncmp(s + k, m, k)) return NULL;
    for (size_t i = k + 1; i + k <= n; ++i)
        if (!strncmp(s + i, m, k)) return s + i;
    return NULL;
}

/* Appends the Markdown inline text s[0..n) to t as HTML. */
static void inline_html(wb_text *t, const char *s, size_t n)
{
    static const struct { const char *mark, *open, *close; int nested; } SPANS[] = {
        {"`", "<code>", "</code>", 0}, {"**", "<b>", "</b>", 1}, {"*", "<i>", "</i>", 1}};
    size_t lit = 0; /* start of the pending literal text */
    for (size_t i = 0; i < n; ++i) {
        for (size_t k = 0; k < sizeof SPANS / sizeof SPANS[0]; ++k) {
            const size_t m = strlen(SPANS[k].mark);
            if (strncmp(s + i, SPANS[k].mark, m)) continue;
            const char *end = closer(s + i, n - i, SPANS[k].mark);
            if (!end) break; /* literal */
            escaped(t, s + lit, i - lit);
            wb_tprintf(t, "%s", SPANS[k].open);
            if (SPANS[k].nested) inline_html(t, s + i + m, (size_t)(end - (s + i + m)));
            else escaped(t, s + i + m, (size_t)(end - (s + i + m)));
            wb_tprintf(t, "%s", SPANS[k].close);
            i = (size_t)(end - s) + m - 1;
            lit = i + 1;
            break;
        }
    }
    escaped(t, s + lit, n - lit);
}

static void render(wb_text *t, const char *s) { inline_html(t, s, strlen(s)); }

/* The common stylesheet of every report. */
static const char CSS[] =
    "body{font-family:sans-serif;max-width:1500px;margin:auto;padding:1em}"
    "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #bbb;padding:3px 6px;vertical-align:top}"
    "th{background:#eee}svg{max-width:100%;height:auto}";

void wb_doc_begin(wb_doc *d, const char *title, const char *css)
{
    memset(d, 0, sizeof *d);
    wb_tprintf(&d->html, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>");
    render(&d->html, title);
    wb_tprintf(&d->html, "</title>\n<style>%s%s</style></head><body>\n", CSS, css ? css : "");
}

/* The formatted text of fmt and ap (caller frees), NULL without memory. */
static char *vformat(const char *fmt, va_list ap)
{
    va_list aq;
    va_copy(aq, ap);
    const int n = vsnprintf(NULL, 0, fmt, aq);
    va_end(aq);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (s) vsnprintf(s, (size_t)n + 1, fmt, ap);
    return s;
}

void wb_doc_heading(wb_doc *d, int level, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *s = vformat(fmt, ap);
    va_end(ap);
    if (!s) return;
    if (level < 1) level = 1;
    if (level > 6) level = 6;
    wb_tprintf(&d->md, "%.*s %s\n\n", level, "######", s);
    wb_tprintf(&d->html, "<h%d>", level);
    render(&d->html, s);
    wb_tprintf(&d->html, "</h%d>\n", level);
    free(s);
}

void wb_doc_para(wb_doc *d, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *s = vformat(fmt, ap);
    va_end(ap);
    if (!s) return;
    wb_tprintf(&d->md, "%s\n\n", s);
    wb_tprintf(&d->html, "<p>");
    render(&d->html, s);
    wb_tprintf(&d->html, "</p>\n");
    free(s);
}

/* One row of cells, <th> or <td>; an empty cell is "| |" in Markdown. */
static void cells(wb_doc *d, const char *cls, const char *tag, const char *const *c)
{
    wb_tprintf(&d->md, "|");
    for (int i = 0; i < d->ncols; ++i) {
        if (c[i][0]) wb_tprintf(&d->md, " %s |", c[i]);
        else wb_tprintf(&d->md, " |");
    }
    wb_tprintf(&d->md, "\n");
    if (cls) wb_tprintf(&d->html, "<tr class=\"%s\">", cls);
    else wb_tprintf(&d->html, "<tr>");
    for (int i = 0; i < d->ncols; ++i) {
        wb_tprintf(&d->html, "<%s>", tag);
        render(&d->html, c[i]);
        wb_tprintf(&d->html, "</%s>", tag);
    }
    wb_tprintf(&d->html, "</tr>\n");
}

void wb_doc_table(wb_doc *d, int ncols, const char *const *head)
{
    d->ncols = ncols;
    wb_tprintf(&d->html, "<table>\n");
    cells(d, NULL, "th", head);
    wb_tprintf(&d->md, "|");
    for (int i = 0; i < ncols; ++i) wb_tprintf(&d->md, "---|");
    wb_tprintf(&d->md, "\n");
}

void wb_doc_row(wb_doc *d, const char *cls, const char *const *c) { cells(d, cls, "td", c); }

void wb_doc_table_end(wb_doc *d)
{
    d->ncols = 0;
    wb_tprintf(&d->md, "\n");
    wb_tprintf(&d->html, "</table>\n");
}

void wb_doc_code(wb_doc *d, const char *lang, const char *text)
{
    const size_t n = strlen(text);
    const int nl = n > 0 && text[n - 1] == '\n';
    wb_tprintf(&d->md, "```%s\n%s%s```\n\n", lang ? lang : "", text, nl ? "" : "\n");
    wb_tprintf(&d->html, "<pre><code>");
    escaped(&d->html, text, n);
    wb_tprintf(&d->html, "</code></pre>\n");
}

void wb_doc_figure(wb_doc *d, const char *dir, const char *name, const char *caption)
{
    wb_tprintf(&d->md, "%s:\n\n![%s](%s.png)\n\n", caption, name, name);
    wb_tprintf(&d->html, "<h3>");
    render(&d->html, caption);
    wb_tprintf(&d->html, "</h3>\n");
    char svg[4300];
    snprintf(svg, sizeof svg, "%s/%s.svg", dir, name);
    wb_text_inline_svg(&d->html, svg);
}

int wb_doc_write(wb_doc *d, const char *dir, const char *base, wb_error *err)
{
    wb_tprintf(&d->html, "</body></html>\n");
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.md", dir, base);
    int rc = d->md.s ? wb_write_text(path, d->md.s, err) : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    snprintf(path, sizeof path, "%s/%s.html", dir, base);
    if (rc == WB_OK) rc = d->html.s ? wb_write_text(path, d->html.s, err) : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    wb_doc_free(d);
    return rc;
}

void wb_doc_free(wb_doc *d)
{
    free(d->md.s);
    free(d->html.s);
    memset(d, 0, sizeof *d);
}
