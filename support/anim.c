/* walkbench — the walker animated (anim.h). */
#include "anim.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "walkbench/report.h"

void wb_anim_track_init(wb_anim_track *t, const char *name, double span)
{
    memset(t, 0, sizeof *t);
    snprintf(t->name, sizeof t->name, "%s", name);
    t->span = span;
    t->frame = LONG_MIN;
}

void wb_anim_track_free(wb_anim_track *t)
{
    free(t->v);
    t->v = NULL;
    t->n = t->cap = 0;
}

void wb_anim_track_add(wb_anim_track *t, const double row[WB_ANIM_COLS])
{
    /* the frame a sample falls in, with a margin for samples meant to be
     * on the frame time and a rounding error before it */
    const double k = floor(row[WB_ANIM_T] * WB_ANIM_FPS + 1e-6);
    if (!isfinite(k) || k <= (double)t->frame) return;
    if (t->n == t->cap && t->span > 0 && t->n > 0) { /* drop what is older than the span */
        const double from = row[WB_ANIM_T] - t->span;
        int drop = 0;
        while (drop < t->n && t->v[(size_t)drop * WB_ANIM_COLS + WB_ANIM_T] < from) ++drop;
        memmove(t->v, t->v + (size_t)drop * WB_ANIM_COLS, (size_t)(t->n - drop) * WB_ANIM_COLS * sizeof *t->v);
        t->n -= drop;
    }
    if (t->n == t->cap) {
        const int cap = t->cap ? 2 * t->cap : 1024;
        double *p = realloc(t->v, (size_t)cap * WB_ANIM_COLS * sizeof *p);
        if (!p) return;
        t->v = p;
        t->cap = cap;
    }
    memcpy(t->v + (size_t)t->n++ * WB_ANIM_COLS, row, WB_ANIM_COLS * sizeof *row);
    t->frame = (long)k;
}

void wb_anim_track_sample(wb_anim_track *t, const wb_sample *s)
{
    if (s->event != WB_EV_NONE) return;
    const double row[WB_ANIM_COLS] = {s->t, s->q[0], s->q[1], s->q[2], s->q[3],
                                      s->foot[0].N, s->foot[0].f, s->foot[1].N, s->foot[1].f};
    wb_anim_track_add(t, row);
}

/* s as a JSON string that may sit inside a <script> element. */
static void json_string(wb_text *h, const char *s)
{
    wb_tprintf(h, "\"");
    for (; *s; ++s) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') wb_tprintf(h, "\\%c", c);
        else if (c < 0x20 || c == '<' || c == '>' || c == '&') wb_tprintf(h, "\\u%04x", c);
        else wb_tprintf(h, "%c", c);
    }
    wb_tprintf(h, "\"");
}

/* Text for HTML, &, < and > escaped. */
static void html_text(wb_text *h, const char *s)
{
    for (; *s; ++s) {
        if (*s == '&') wb_tprintf(h, "&amp;");
        else if (*s == '<') wb_tprintf(h, "&lt;");
        else if (*s == '>') wb_tprintf(h, "&gt;");
        else wb_tprintf(h, "%c", *s);
    }
}

/* The drawing: every .wb-anim element not yet started, from its data. */
static const char SCRIPT[] =
    "(function(){\n"
    "if(!window.wbAnim)window.wbAnim=function(box){\n"
    "var D=JSON.parse(box.querySelector('script.wb-anim-data').textContent);\n"
    "var T=D.tracks,cg=Math.cos(D.gamma),sg=Math.sin(D.gamma),L=Math.max(D.legs[0].l,D.legs[1].l);\n"
    "var t0=Infinity,t1=-Infinity;\n"
    "T.forEach(function(k){if(k.t.length){t0=Math.min(t0,k.t[0]);t1=Math.max(t1,k.t[k.t.length-1]);}});\n"
    "if(!(t1>=t0)){t0=0;t1=0;}\n"
    "var play=box.querySelector('.wb-play'),speed=box.querySelector('.wb-speed'),\n"
    "    slider=box.querySelector('.wb-time'),label=box.querySelector('.wb-clock'),grid=box.querySelector('.wb-panels');\n"
    "slider.min=t0;slider.max=t1;slider.step=1/D.fps;slider.value=t0;\n"
    "var P=T.map(function(k){var c=document.createElement('canvas');c.width=400;c.height=280;\n"
    "  c.style.cssText='border:1px solid #bbb;margin:0 6px 6px 0;background:#fff';grid.appendChild(c);return{k:k,c:c};});\n"
    "var clock=t0,running=false,last=null;\n"
    "function at(k,t){var a=0,b=k.t.length-1;if(b<0||t<k.t[0]-1/D.fps)return -1;\n"
    "  while(a<b){var m=(a+b+1)>>1;if(k.t[m]<=t)a=m;else b=m-1;}return a;}\n"
    "function arrow(x,a,b,col){var dx=b[0]-a[0],dy=b[1]-a[1],n=Math.sqrt(dx*dx+dy*dy);if(n<1)return;\n"
    "  var ux=dx/n,uy=dy/n,h=Math.min(9,0.4*n);x.strokeStyle=x.fillStyle=col;x.lineWidth=2;x.beginPath();\n"
    "  x.moveTo(a[0],a[1]);x.lineTo(b[0]-ux*h,b[1]-uy*h);x.stroke();x.beginPath();x.moveTo(b[0],b[1]);\n"
    "  x.lineTo(b[0]-ux*h-uy*h*0.5,b[1]-uy*h+ux*h*0.5);x.lineTo(b[0]-ux*h+uy*h*0.5,b[1]-uy*h-ux*h*0.5);x.fill();}\n"
    "var x;\n"
    "function draw(p){var c=p.c,k=p.k,W=c.width,H=c.height,i=at(k,clock);x=c.getContext('2d');\n"
    "  x.clearRect(0,0,W,H);x.fillStyle='#222';x.font='bold 13px sans-serif';x.fillText(k.name,8,17);\n"
    "  x.font='12px sans-serif';\n"
    "  if(i<0){x.fillText(k.t.length?'starts at t = '+k.t[0].toFixed(2)+' s':'no trajectory to show',8,35);return;}\n"
    "  var X0=k.x0[i],Y0=k.y0[i],s=0.45*H/L,fs=0.5*L/D.weight;\n"
    "  function S(X,Y){var dx=X-X0,dy=Y-Y0;return[W/2+(dx*cg+dy*sg)*s,0.32*H-(-dx*sg+dy*cg)*s];}\n"
    "  var span=W/s,a=S(X0-span,0),b=S(X0+span,0),e=S(X0+span,-span),f=S(X0-span,-span);\n"
    "  x.fillStyle='#e8e4da';x.beginPath();x.moveTo(a[0],a[1]);x.lineTo(b[0],b[1]);x.lineTo(e[0],e[1]);\n"
    "  x.lineTo(f[0],f[1]);x.fill();x.strokeStyle='#555';x.lineWidth=1.5;x.beginPath();x.moveTo(a[0],a[1]);\n"
    "  x.lineTo(b[0],b[1]);x.stroke();x.lineWidth=1;\n"
    "  for(var X=Math.ceil((X0-span)*10)/10;X<X0+span;X+=0.1){var u=S(X,0),v=S(X,-0.015);\n"
    "    x.beginPath();x.moveTo(u[0],u[1]);x.lineTo(v[0],v[1]);x.stroke();}\n"
    "  var hip=S(X0,Y0),txt=[];\n"
    "  for(var j=0;j<2;++j){var th=k['th'+(j+1)][i],r=D.legs[j].r,lr=D.legs[j].l-r,col=j?'#ff7f0e':'#1f77b4';\n"
    "    var FX=X0+lr*Math.sin(th),FY=Y0-lr*Math.cos(th),F=S(FX,FY);\n"
    "    x.strokeStyle=col;x.lineWidth=4;x.beginPath();x.moveTo(hip[0],hip[1]);x.lineTo(F[0],F[1]);x.stroke();\n"
    "    x.lineWidth=2;x.beginPath();x.arc(F[0],F[1],Math.max(r*s,1),0,2*Math.PI);x.stroke();\n"
    "    var N=k['N'+(j+1)][i],fr=k['f'+(j+1)][i];\n"
    "    if(Math.abs(N)+Math.abs(fr)>1e-3*D.weight)arrow(x,S(FX,FY-r),S(FX+fr*fs,FY-r+N*fs),'#d62728');\n"
    "    txt.push('N'+(j+1)+' '+N.toFixed(1)+' N, f'+(j+1)+' '+fr.toFixed(2)+' N');}\n"
    "  x.fillStyle='#222';x.beginPath();x.arc(hip[0],hip[1],4,0,2*Math.PI);x.fill();\n"
    "  x.fillText('t = '+k.t[i].toFixed(3)+' s   x0 = '+X0.toFixed(3)+' m',8,H-26);x.fillText(txt.join('   '),8,H-9);}\n"
    "function render(){label.textContent='t = '+clock.toFixed(2)+' s';slider.value=clock;P.forEach(draw);}\n"
    "function tick(now){if(!running){last=null;return;}\n"
    "  if(last!==null){clock+=(now-last)/1000*parseFloat(speed.value);\n"
    "    if(clock>t1)clock=t1>t0?t0+(clock-t1)%(t1-t0):t0;}\n"
    "  last=now;render();requestAnimationFrame(tick);}\n"
    "function toggle(){running=!running;play.textContent=running?'pause':'play';if(running)requestAnimationFrame(tick);}\n"
    "play.onclick=toggle;\n"
    "slider.oninput=function(){clock=parseFloat(slider.value);render();};\n"
    "render();if(D.autoplay)toggle();};\n"
    "document.querySelectorAll('.wb-anim').forEach(function(b){if(!b.dataset.started){b.dataset.started=1;window.wbAnim(b);}});\n"
    "})();\n";

/* The first frame within the track's span. */
static int first_frame(const wb_anim_track *t)
{
    int i = 0;
    if (t->span > 0 && t->n > 0) {
        const double from = t->v[(size_t)(t->n - 1) * WB_ANIM_COLS + WB_ANIM_T] - t->span;
        while (t->v[(size_t)i * WB_ANIM_COLS + WB_ANIM_T] < from) ++i;
    }
    return i;
}

static void column(wb_text *h, const wb_anim_track *t, const char *key, int col, int decimals)
{
    wb_tprintf(h, ",\"%s\":[", key);
    const int first = first_frame(t);
    for (int i = first; i < t->n; ++i) {
        if (i > first) wb_tprintf(h, ",");
        wb_tfixed(h, t->v[(size_t)i * WB_ANIM_COLS + col], decimals);
    }
    wb_tprintf(h, "]");
}

void wb_anim_html(wb_text *h, const wb_desc *d, const wb_anim_track *tracks, int n, int autoplay)
{
    wb_tprintf(h, "<div class=\"wb-anim\" style=\"margin:1em 0\">\n"
                  "<div style=\"margin-bottom:6px\"><button class=\"wb-play\" type=\"button\">play</button> "
                  "speed <select class=\"wb-speed\">");
    static const char *const speeds[] = {"0.1", "0.25", "0.5", "1", "2"};
    for (size_t i = 0; i < sizeof speeds / sizeof speeds[0]; ++i)
        wb_tprintf(h, "<option value=\"%s\"%s>%s&times;</option>", speeds[i], strcmp(speeds[i], "1") ? "" : " selected",
                   speeds[i]);
    wb_tprintf(h, "</select> <input class=\"wb-time\" type=\"range\" style=\"width:50%%;vertical-align:middle\"> "
                  "<span class=\"wb-clock\"></span></div>\n"
                  "<div class=\"wb-panels\" style=\"display:flex;flex-wrap:wrap\"></div>\n"
                  "<p style=\"font-size:13px;color:#444\">The ramp at slope &gamma; = ");
    wb_tfixed(h, d->gamma, 6);
    wb_tprintf(h, " rad (ticks every 0.1 m), each leg from the hip to its foot&rsquo;s centre "
                  "(<span style=\"color:#1f77b4\">leg 1</span>, <span style=\"color:#ff7f0e\">leg 2</span>), "
                  "the foot a circle of its radius; <span style=\"color:#d62728\">the contact force</span> "
                  "(f, N) at each foot, drawn from its lowest point, the walker&rsquo;s weight as long as half "
                  "a leg.  Each panel follows its hip; one clock for all, %d frames a second.</p>\n",
               WB_ANIM_FPS);
    const double weight = wb_desc_total_mass(d) * d->g;
    wb_tprintf(h, "<script type=\"application/json\" class=\"wb-anim-data\">{\"gamma\":");
    wb_tfixed(h, d->gamma, 9);
    wb_tprintf(h, ",\"legs\":[");
    for (int j = 0; j < 2; ++j) {
        wb_tprintf(h, "%s{\"l\":", j ? "," : "");
        wb_tfixed(h, d->leg[j].l, 9);
        wb_tprintf(h, ",\"r\":");
        wb_tfixed(h, d->leg[j].r, 9);
        wb_tprintf(h, "}");
    }
    wb_tprintf(h, "],\"weight\":");
    wb_tfixed(h, weight, 6);
    wb_tprintf(h, ",\"fps\":%d,\"autoplay\":%s,\"tracks\":[", WB_ANIM_FPS, autoplay ? "true" : "false");
    static const struct { const char *key; int col, decimals; } COLS[] = {
        {"t", WB_ANIM_T, 6},       {"x0", WB_ANIM_X0, 5}, {"y0", WB_ANIM_Y0, 5}, {"th1", WB_ANIM_TH1, 5},
        {"th2", WB_ANIM_TH2, 5},   {"N1", WB_ANIM_N1, 3}, {"f1", WB_ANIM_F1, 3}, {"N2", WB_ANIM_N2, 3},
        {"f2", WB_ANIM_F2, 3}};
    for (int k = 0; k < n; ++k) {
        wb_tprintf(h, "%s\n{\"name\":", k ? "," : "");
        json_string(h, tracks[k].name);
        for (size_t c = 0; c < sizeof COLS / sizeof COLS[0]; ++c)
            column(h, &tracks[k], COLS[c].key, COLS[c].col, COLS[c].decimals);
        wb_tprintf(h, "}");
    }
    wb_tprintf(h, "]}</script>\n<script>\n%s</script>\n</div>\n", SCRIPT);
}

int wb_anim_page(const char *path, const char *title, const wb_desc *d, const wb_anim_track *tracks, int n,
                 wb_error *err)
{
    wb_text h = {0};
    wb_tprintf(&h, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>");
    html_text(&h, title);
    wb_tprintf(&h, "</title></head>\n<body style=\"font-family:sans-serif;margin:1em\">\n<h1 style=\"font-size:20px\">");
    html_text(&h, title);
    wb_tprintf(&h, "</h1>\n");
    wb_anim_html(&h, d, tracks, n, 1);
    wb_tprintf(&h, "</body></html>\n");
    const int rc = h.s ? wb_write_text(path, h.s, err) : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    free(h.s);
    return rc;
}
