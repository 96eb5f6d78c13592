//! The gallery's page around its sections: the style, the navigation, and
//! the scripts that sort tables and open a linked row. Everything is inline,
//! so the page works offline.

use crate::cmd::chart::escape;
use std::fmt::Write as _;

/// One part of the page, linked from the navigation.
pub(super) struct Section {
    pub(super) id: &'static str,
    /// Its name in the navigation.
    pub(super) nav: &'static str,
    pub(super) title: &'static str,
    pub(super) html: String,
}

const STYLE: &str = "\
body{font-family:sans-serif;background:#1b1b1f;color:#ddd;margin:0;padding:0 2em 4em;line-height:1.45}\
h1{margin:.5em 0 .1em;font-size:1.7em}h1 small{font-size:45%;font-weight:normal;margin-left:1em}\
h2{margin-top:2em;border-bottom:1px solid #333}#findings h2{margin-top:.6em}#findings h3{margin:.7em 0 .2em}\
nav{position:sticky;top:0;z-index:5;background:#1b1b1f;padding:.5em 0;border-bottom:1px solid #333}\
nav a{margin-right:1.2em}\
a{color:#9cf}code{color:#9cf}small{color:#999}\
.scroll{overflow-x:auto;max-width:100%}\
.grid{overflow:auto;max-height:85vh;max-width:100%;border:1px solid #333}\
.grid table{border-collapse:separate;border-spacing:0}\
.grid td,.grid th{padding:4px;text-align:center;vertical-align:top;font-size:90%}\
.grid thead th{position:sticky;top:0;z-index:2;background:#1b1b1f}\
.grid tbody th{position:sticky;left:0;z-index:1;background:#1b1b1f;min-width:8em;max-width:12em}\
.grid thead th:first-child{left:0;z-index:3}\
.grid img{width:200px;border:1px solid #444;display:block}\
figure.chart{margin:1.2em 0}\
figure.chart img{width:900px;max-width:100%;display:block;background:#fff}\
figcaption{color:#bbb;max-width:900px;margin-top:.3em}\
table{border-collapse:collapse}\
table.data td,table.data th{border:1px solid #444;padding:4px 7px;text-align:right;font-size:88%}\
table.data thead th{background:#2a2a30;cursor:pointer}\
table.data thead th[data-dir=asc]::after{content:' \\25b4'}table.data thead th[data-dir=desc]::after{content:' \\25be'}\
table.findings td,table.findings th{text-align:left;font-size:95%}\
table.picked{margin-bottom:.4em}\
.hit{outline:2px solid #fc6}\
details{margin:.4em 0 1em}summary{cursor:pointer;color:#9cf}\
p.rule{color:#aaa;max-width:70em;margin:.1em 0 .4em;font-size:90%}\
table.findings td,table.findings th{padding:3px 7px}";

/// Sorting by a click on a header (numbers as numbers), and opening the
/// `<details>` around the element the address names.
const SCRIPT: &str = "(function(){\
function key(c){var t=c.textContent.trim(),n=parseFloat(t);return isNaN(n)?t.toLowerCase():n;}\
document.querySelectorAll('table.sortable').forEach(function(t){\
if(!t.tHead)return;var hs=t.tHead.rows[0].cells;\
Array.prototype.forEach.call(hs,function(h,i){h.title='sort by this column';h.addEventListener('click',function(){\
var b=t.tBodies[0],rows=Array.prototype.slice.call(b.rows),up=h.dataset.dir!=='asc';\
rows.sort(function(x,y){var a=key(x.cells[i]),c=key(y.cells[i]);if(typeof a!==typeof c){a=String(a);c=String(c);}return (a<c?-1:a>c?1:0)*(up?1:-1);});\
rows.forEach(function(r){b.appendChild(r);});\
Array.prototype.forEach.call(hs,function(o){delete o.dataset.dir;});h.dataset.dir=up?'asc':'desc';});});});\
function reveal(){var id=decodeURIComponent(location.hash.slice(1));var e=id&&document.getElementById(id);if(!e)return;\
for(var d=e.closest('details');d;d=d.parentElement&&d.parentElement.closest('details'))d.open=true;\
document.querySelectorAll('.hit').forEach(function(x){x.classList.remove('hit');});\
e.classList.add('hit');e.scrollIntoView({block:'center'});}\
window.addEventListener('hashchange',reveal);reveal();})();";

/// The whole page: title, adapter, navigation, the sections in order, and
/// a closing line.
pub(super) fn page(adapter: &str, sections: &[Section], closing: &str) -> String {
    let mut h = format!(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width\"><title>texmap gallery</title><style>{STYLE}</style></head><body><h1>texmap gallery<small>adapter: {}</small></h1><nav>",
        escape(adapter)
    );
    for s in sections {
        let _ = write!(h, "<a href=\"#{}\">{}</a>", s.id, escape(s.nav));
    }
    h.push_str("</nav>\n");
    for s in sections {
        let _ = write!(
            h,
            "<section id=\"{}\"><h2>{}</h2>\n{}</section>\n",
            s.id,
            escape(s.title),
            s.html
        );
    }
    let _ = writeln!(
        h,
        "<p><small>{}</small></p><script>{SCRIPT}</script></body></html>",
        escape(closing)
    );
    h
}
