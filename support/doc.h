/* walkbench — a report written once, as Markdown, and rendered as HTML.
 *
 * `walkbench bench` and `walkbench paper` each write their report as a
 * .md (readable as text, rendered by any forge) and a self-contained .html.
 * The calls below write the Markdown -- headings, paragraphs, tables and
 * figures, text in Markdown's inline markup (**bold**, *italic*, `code`)
 * -- and wb_doc_write renders it into the .html with cmark-gfm, GitHub's
 * flavour with its tables, so the two show the same content and every table
 * is a table.  In the .html each figure is its SVG inline, each SVG's ids
 * (PLplot's glyphs and clip paths) prefixed with the figure's own
 * namespace, so that no two figures share one, and each run of stroked
 * paths of one style (cairo writes every line PLplot draws as an element
 * of its own) made one path, its coordinates to a hundredth of a pixel:
 * the same picture in a fifth of the bytes; raw HTML in the text is
 * passed through, as in GitHub's Markdown.
 */
#ifndef WALKBENCH_DOC_H
#define WALKBENCH_DOC_H

#include "textbuf.h"
#include "walkbench/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wb_doc {
    wb_text md;         /**< the document */
    wb_text head;       /**< the HTML page up to its <body> */
    wb_text rows;       /**< each table body row's HTML class, one a line ("" for none) */
    wb_text figs;       /**< each figure: "NAME.png\tDIR/NAME.svg", one a line */
    int ncols;          /**< columns of the table being written, 0 outside one */
    char **raw;         /**< HTML-only blocks (wb_doc_raw), put in place of */
    int nraw;           /**< their markers after the Markdown is rendered */
} wb_doc;

/** Starts a document: zeroes d and opens the HTML page with its title and
 *  the common stylesheet, then css (nullable) -- the report's own rules
 *  (row classes, alignment). */
void wb_doc_begin(wb_doc *d, const char *title, const char *css);

/** A heading of level 1 to 6. */
void wb_doc_heading(wb_doc *d, int level, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/** A paragraph. */
void wb_doc_para(wb_doc *d, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/** Opens a table of ncols columns with their heads.  In heads and cells a
 *  '|' is text (escaped in the Markdown), a newline a space. */
void wb_doc_table(wb_doc *d, int ncols, const char *const *head);

/** A row of the open table: ncols cells; cls (nullable) is the HTML row's
 *  class, for the stylesheet of wb_doc_begin. */
void wb_doc_row(wb_doc *d, const char *cls, const char *const *cells);

/** Closes the open table. */
void wb_doc_table_end(wb_doc *d);

/** A block of code or configuration text, shown verbatim: a fenced block
 *  (```lang) in the .md, which the .html renders as <pre><code>.  lang
 *  (nullable) names its language for the .md's highlighting. */
void wb_doc_code(wb_doc *d, const char *lang, const char *text);

/** A figure drawn by wb_plot_page into dir as name.png and name.svg: the
 *  caption, then the PNG by reference (Markdown) or the SVG inline (HTML,
 *  read from dir by wb_doc_write; the PNG's reference if it is missing). */
void wb_doc_figure(wb_doc *d, const char *dir, const char *name, const char *caption);

/** A piece of the HTML only, written as is (an animation: anim.h); the
 *  Markdown gets the paragraph md (nullable: nothing) in its place. */
void wb_doc_raw(wb_doc *d, const char *md, const char *html);

/** Closes the document and writes dir/base.md and dir/base.html, each
 *  atomically; frees d's text whatever the outcome.  Returns WB_OK,
 *  WB_ERR_IO (message in err) or WB_ERR_NOMEM. */
int wb_doc_write(wb_doc *d, const char *dir, const char *base, wb_error *err);

/** Frees d's text without writing it (d may be written again after
 *  wb_doc_begin). */
void wb_doc_free(wb_doc *d);

#ifdef __cplusplus
}
#endif
#endif
