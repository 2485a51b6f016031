/* walkbench — reports as Markdown, rendered as HTML by cmark-gfm (doc.h). */
#include "doc.h"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm.h>
#include <math.h>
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

/* The common stylesheet of every report. */
static const char CSS[] =
    "body{font-family:sans-serif;max-width:1500px;margin:auto;padding:1em}"
    "table{border-collapse:collapse;font-size:13px;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 6px;"
    "vertical-align:top}th{background:#eee}svg{max-width:100%;height:auto}";

void wb_doc_begin(wb_doc *d, const char *title, const char *css)
{
    memset(d, 0, sizeof *d);
    wb_tprintf(&d->head, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>");
    escaped(&d->head, title, strlen(title));
    wb_tprintf(&d->head, "</title>\n<style>%s%s</style></head><body>\n", CSS, css ? css : "");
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
    free(s);
}

/* One row of cells; an empty cell is "| |", a '|' in a cell "\|" (GFM
 * reads it as text, inside code too), a newline a space. */
static void cells(wb_doc *d, const char *const *c)
{
    wb_tprintf(&d->md, "|");
    for (int i = 0; i < d->ncols; ++i) {
        wb_tprintf(&d->md, " ");
        for (const char *s = c[i]; *s; ++s) {
            const size_t n = strcspn(s, "|\n");
            wb_tprintf(&d->md, "%.*s", (int)n, s);
            s += n;
            if (!*s) break;
            wb_tprintf(&d->md, "%s", *s == '|' ? "\\|" : " ");
        }
        wb_tprintf(&d->md, "%s|", c[i][0] ? " " : "");
    }
    wb_tprintf(&d->md, "\n");
}

void wb_doc_table(wb_doc *d, int ncols, const char *const *head)
{
    d->ncols = ncols;
    cells(d, head);
    wb_tprintf(&d->md, "|");
    for (int i = 0; i < ncols; ++i) wb_tprintf(&d->md, "---|");
    wb_tprintf(&d->md, "\n");
}

void wb_doc_row(wb_doc *d, const char *cls, const char *const *c)
{
    cells(d, c);
    wb_tprintf(&d->rows, "%s\n", cls ? cls : "");
}

void wb_doc_table_end(wb_doc *d)
{
    d->ncols = 0;
    wb_tprintf(&d->md, "\n");
}

void wb_doc_code(wb_doc *d, const char *lang, const char *text)
{
    const size_t n = strlen(text);
    const int nl = n > 0 && text[n - 1] == '\n';
    /* cmark renders the fenced block as <pre><code>, escaped */
    wb_tprintf(&d->md, "```%s\n%s%s```\n\n", lang ? lang : "", text, nl ? "" : "\n");
}

void wb_doc_figure(wb_doc *d, const char *dir, const char *name, const char *caption)
{
    wb_tprintf(&d->md, "%s:\n\n![%s](%s.png)\n\n", caption, name, name);
    wb_tprintf(&d->figs, "%s.png\t%s/%s.svg\n", name, dir, name);
}

/* ---- the HTML ------------------------------------------------------------------ */

/* The SVG file listed in figs for the image url, NULL if none (caller frees). */
static char *figure_svg(const char *figs, const char *url)
{
    const size_t n = strlen(url);
    for (const char *l = figs; l && *l;) {
        const char *tab = strchr(l, '\t'), *end = strchr(l, '\n');
        if (!tab || !end) break;
        if ((size_t)(tab - l) == n && !strncmp(l, url, n)) {
            char path[4400];
            snprintf(path, sizeof path, "%.*s", (int)(end - tab - 1), tab + 1);
            return wb_read_file(path, NULL);
        }
        l = end + 1;
    }
    return NULL;
}

/* The inlined SVG made small.  Cairo writes every line PLplot draws as a
 * <path> element of its own, one a line of text,
 *   <path style="fill:none;stroke-width:1;...;" d="M 81.300781 1315.675781 L 90.835938 1315.675781 "
 *    transform="matrix(1,0,0,-1,0,1400)"/>
 * about 230 bytes of style around the points, each to a millionth of a
 * pixel; and PLplot draws each tick of an axis, and a dashed curve a
 * segment at a time, as a line of its own: of the bench's 23 MB of figures
 * most was that.  A run of such elements with one style and transform and
 * no fill is one path of as many subpaths, which strokes the same pixels
 * in the same paint; so compact_svg makes each run one element, its
 * numbers to a hundredth of a pixel.  Every other line is kept as it is. */

/* The parts of a stroked path's line [s, e): its style, its data and what
 * follows them (the transform and the tag's end); 0 if it is not one. */
typedef struct svg_path {
    const char *style, *d, *rest;
    size_t nstyle, nd, nrest;
} svg_path;

static int stroked_path(const char *s, const char *e, svg_path *p)
{
    static const char OPEN[] = "<path style=\"", MID[] = "\" d=\"";
    if ((size_t)(e - s) < sizeof OPEN || strncmp(s, OPEN, sizeof OPEN - 1)) return 0;
    p->style = s + sizeof OPEN - 1;
    const char *q = p->style;
    while (q < e && *q != '"') ++q;
    if ((size_t)(e - q) < sizeof MID || strncmp(q, MID, sizeof MID - 1)) return 0;
    p->nstyle = (size_t)(q - p->style);
    p->d = q + sizeof MID - 1;
    q = p->d;
    while (q < e && *q != '"') ++q;
    if (q == e) return 0;
    p->nd = (size_t)(q - p->d);
    p->rest = q + 1;
    p->nrest = (size_t)(e - p->rest);
    /* a fill would paint the overlaps of merged subpaths otherwise */
    char style[512];
    if (p->nstyle >= sizeof style) return 0;
    memcpy(style, p->style, p->nstyle);
    style[p->nstyle] = '\0';
    return strstr(style, "fill:none") && p->nrest >= 2 && !strncmp(e - 2, "/>", 2);
}

/* Appends path data d[0..n) to t, each number to 0.01, a space before
 * each token, and no command that the one before implies (SVG reads the
 * coordinates after M or L as a line to them, after C as another curve):
 * *last is the last command written (0 before any). */
static void rounded_path(wb_text *t, const char *d, size_t n, char *last)
{
    for (size_t i = 0; i < n;) {
        while (i < n && d[i] == ' ') ++i;
        size_t j = i;
        while (j < n && d[j] != ' ') ++j;
        if (j == i) break;
        char tok[64], *end = NULL;
        double v = 0;
        if (j - i < sizeof tok) {
            memcpy(tok, d + i, j - i);
            tok[j - i] = '\0';
            v = strtod(tok, &end);
        }
        const int number = end == tok + (j - i) && end != tok && isfinite(v);
        const char cmd = number || j - i != 1 ? 0 : d[i];
        const int implied = (cmd == 'L' && (*last == 'M' || *last == 'L')) || (cmd == 'C' && *last == 'C');
        if (cmd) *last = cmd;
        if (!implied) {
            wb_tprintf(t, " ");
            if (number) wb_tfixed(t, v, 2);
            else wb_tprintf(t, "%.*s", (int)(j - i), d + i);
        }
        i = j;
    }
}

/* svg with each run of stroked paths of one style and transform as one
 * path (caller frees; NULL without memory). */
static char *compact_svg(const char *svg)
{
    wb_text t = {0};
    svg_path run = {0};
    int open = 0; /* a run's element is being written */
    char last = 0; /* its last path command */
    for (const char *s = svg; *s;) {
        const char *e = strchr(s, '\n');
        const char *next = e ? e + 1 : s + strlen(s);
        if (!e) e = next;
        svg_path p;
        const int stroked = stroked_path(s, e, &p);
        const int same = open && stroked && p.nstyle == run.nstyle && p.nrest == run.nrest &&
                         !memcmp(p.style, run.style, p.nstyle) && !memcmp(p.rest, run.rest, p.nrest);
        if (open && !same) {
            wb_tprintf(&t, "\"%.*s\n", (int)run.nrest, run.rest);
            open = 0;
        }
        if (stroked) {
            if (!open) wb_tprintf(&t, "<path style=\"%.*s\" d=\"", (int)p.nstyle, p.style), last = 0;
            rounded_path(&t, p.d, p.nd, &last);
            run = p;
            open = 1;
        } else {
            wb_tprintf(&t, "%.*s", (int)(next - s), s);
        }
        s = next;
    }
    if (open) wb_tprintf(&t, "\"%.*s\n", (int)run.nrest, run.rest);
    return t.s;
}

/* Appends the <svg> element of svg (what precedes it, the XML declaration,
 * dropped) with every id and every reference to one -- id="X",
 * href="#X" (xlink:href too) and url(#X) -- prefixed by ns. */
static void namespaced_svg(wb_text *t, const char *svg, const char *ns)
{
    static const char *const MARKS[] = {" id=\"", "\tid=\"", "\nid=\"", "href=\"#", "url(#", "url('#", "url(\"#"};
    const char *s = strstr(svg, "<svg");
    if (!s) return;
    const char *lit = s;
    while (*s) {
        size_t m = 0;
        for (size_t k = 0; k < sizeof MARKS / sizeof MARKS[0] && !m; ++k)
            if (!strncmp(s, MARKS[k], strlen(MARKS[k]))) m = strlen(MARKS[k]);
        if (!m) {
            ++s;
            continue;
        }
        wb_tprintf(t, "%.*s%s", (int)(s + m - lit), lit, ns);
        s += m;
        lit = s;
    }
    wb_tprintf(t, "%s", lit);
}

/* Appends html to t, the k-th <tr> inside a <tbody> given the k-th line of
 * rows as its class (if not empty).  cmark-gfm writes the head row in
 * <thead>, the others in <tbody>, and escapes '<' in text: every such tag
 * is a table's. */
static void with_row_classes(wb_text *t, const char *html, const char *rows)
{
    const char *lit = html, *s = html, *row = rows ? rows : "";
    int body = 0;
    while ((s = strchr(s, '<'))) {
        if (!strncmp(s, "<tbody>", 7)) body = 1;
        else if (!strncmp(s, "</tbody>", 8)) body = 0;
        else if (body && !strncmp(s, "<tr>", 4) && *row) {
            const size_t n = strcspn(row, "\n");
            if (n) wb_tprintf(t, "%.*s<tr class=\"%.*s\">", (int)(s - lit), lit, (int)n, row), lit = s + 4;
            row += n + (row[n] == '\n');
        }
        ++s;
    }
    wb_tprintf(t, "%s", lit);
}

/* The HTML page of d (caller frees; NULL without memory): the head, the
 * Markdown rendered by cmark-gfm with its table extension, each listed
 * figure's image replaced by its SVG, compacted (compact_svg), in a
 * namespace of its own ("f1-", "f2-", ...), each table body row with its
 * class. */
/* The marker of raw block k in the Markdown: an HTML comment, which
 * cmark-gfm passes through as an HTML block and a Markdown reader hides. */
#define RAW_MARKER "<!-- wb-raw %d -->"

void wb_doc_raw(wb_doc *d, const char *md, const char *html)
{
    if (md) wb_tprintf(&d->md, "%s\n\n", md);
    if (!html) return;
    char **more = realloc(d->raw, (size_t)(d->nraw + 1) * sizeof *more);
    char *copy = strdup(html);
    if (!more || !copy) {
        if (more) d->raw = more;
        free(copy);
        return;
    }
    d->raw = more;
    d->raw[d->nraw] = copy;
    wb_tprintf(&d->md, RAW_MARKER "\n\n", d->nraw);
    d->nraw++;
}

/* body with every raw block's marker replaced by the block. */
static char *with_raw(const wb_doc *d, char *body)
{
    if (!d->nraw) return body;
    wb_text out = {0};
    const char *p = body;
    for (;;) {
        const char *m = strstr(p, "<!-- wb-raw ");
        int k = -1, used = 0;
        if (m && sscanf(m, RAW_MARKER "%n", &k, &used) == 1 && used > 0 && k >= 0 && k < d->nraw) {
            wb_tprintf(&out, "%.*s%s", (int)(m - p), p, d->raw[k]);
            p = m + used;
            continue;
        }
        if (m) { /* not one of ours: keep it */
            wb_tprintf(&out, "%.*s", (int)(m - p) + 1, p);
            p = m + 1;
            continue;
        }
        wb_tprintf(&out, "%s", p);
        break;
    }
    free(body);
    return out.s;
}

static char *render_html(const wb_doc *d)
{
    cmark_gfm_core_extensions_ensure_registered();
    cmark_parser *p = cmark_parser_new(CMARK_OPT_DEFAULT);
    cmark_syntax_extension *table = cmark_find_syntax_extension("table");
    if (!p || !table || !cmark_parser_attach_syntax_extension(p, table)) {
        if (p) cmark_parser_free(p);
        return NULL;
    }
    cmark_parser_feed(p, d->md.s ? d->md.s : "", d->md.n);
    cmark_node *doc = cmark_parser_finish(p);
    /* the images first, then their replacement: not while iterating */
    int nimg = 0, cap = 0;
    cmark_node **img = NULL;
    cmark_iter *it = doc ? cmark_iter_new(doc) : NULL;
    for (cmark_event_type ev; it && (ev = cmark_iter_next(it)) != CMARK_EVENT_DONE;) {
        cmark_node *n = cmark_iter_get_node(it);
        if (ev != CMARK_EVENT_ENTER || cmark_node_get_type(n) != CMARK_NODE_IMAGE) continue;
        if (nimg == cap) {
            cap = cap ? 2 * cap : 16;
            cmark_node **grown = realloc(img, (size_t)cap * sizeof *img);
            if (!grown) break;
            img = grown;
        }
        img[nimg++] = n;
    }
    if (it) cmark_iter_free(it);
    for (int i = 0, fig = 0; i < nimg; ++i) {
        char *svg = figure_svg(d->figs.s, cmark_node_get_url(img[i]));
        char *small = svg ? compact_svg(svg) : NULL;
        free(svg);
        if (!small) continue;
        wb_text inl = {0};
        char ns[32];
        snprintf(ns, sizeof ns, "f%d-", ++fig);
        namespaced_svg(&inl, small, ns);
        free(small);
        cmark_node *raw = cmark_node_new(CMARK_NODE_HTML_INLINE);
        if (raw && inl.s && cmark_node_set_literal(raw, inl.s) && cmark_node_replace(img[i], raw))
            cmark_node_free(img[i]);
        else if (raw)
            cmark_node_free(raw);
        free(inl.s);
    }
    free(img);
    char *body = doc ? cmark_render_html(doc, CMARK_OPT_UNSAFE, cmark_parser_get_syntax_extensions(p)) : NULL;
    if (doc) cmark_node_free(doc);
    cmark_parser_free(p);
    if (body) body = with_raw(d, body);
    if (!body) return NULL;
    wb_text page = {0};
    wb_tprintf(&page, "%s", d->head.s ? d->head.s : "");
    with_row_classes(&page, body, d->rows.s);
    wb_tprintf(&page, "</body></html>\n");
    free(body);
    return page.s;
}

int wb_doc_write(wb_doc *d, const char *dir, const char *base, wb_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.md", dir, base);
    int rc = d->md.s ? wb_write_text(path, d->md.s, err) : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    char *html = rc == WB_OK ? render_html(d) : NULL;
    snprintf(path, sizeof path, "%s/%s.html", dir, base);
    if (rc == WB_OK) rc = html ? wb_write_text(path, html, err) : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    free(html);
    wb_doc_free(d);
    return rc;
}

void wb_doc_free(wb_doc *d)
{
    free(d->md.s);
    free(d->head.s);
    free(d->rows.s);
    free(d->figs.s);
    for (int i = 0; i < d->nraw; ++i) free(d->raw[i]);
    free(d->raw);
    memset(d, 0, sizeof *d);
}
