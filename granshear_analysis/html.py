"""index.html beside every index.md a report writes: the same page, readable in a browser
with its figures (a small Markdown subset: headings, paragraphs, lists, tables, images,
code blocks, `code` and **bold**), and the check that every figure it names is there.

* to_html(markdown, title)   the page as HTML; each image reports its own loading into the
                             page's #figures-loaded element (read by a headless browser)
* write_beside(md_path)      index.html beside index.md
* missing_figures(html_path) the figures the page names that do not exist
"""
import html
import os
import re

from .files import write_atomic

_IMG = re.compile(r"!\[([^\]]*)\]\(([^)]+)\)")


def _inline(text):
    t = html.escape(text, quote=False)
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    t = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", t)
    t = re.sub(r"(?<![*\w])\*([^*\s][^*]*)\*(?![*\w])", r"<em>\1</em>", t)
    return t


def _table(lines):
    rows = [[c.strip() for c in l.strip().strip("|").split("|")] for l in lines]
    head, body = rows[0], [r for r in rows[1:] if not all(set(c) <= set("-: ") for c in r)]
    out = ["<table><thead><tr>" + "".join("<th>%s</th>" % _inline(c) for c in head) + "</tr></thead><tbody>"]
    out += ["<tr>" + "".join("<td>%s</td>" % _inline(c) for c in r) + "</tr>" for r in body]
    return "\n".join(out + ["</tbody></table>"])


STYLE = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.45}
table{border-collapse:collapse;font-size:0.85em;margin:1em 0;display:block;overflow-x:auto}
td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}th{background:#f3f3f3}
img{max-width:100%;display:block;margin:1em 0;border:1px solid #eee}code{background:#f5f5f5}
pre{background:#f5f5f5;padding:0.6em;overflow-x:auto}"""

SCRIPT = """<script>
function granshearCount(){var imgs=document.images,ok=0;for(var i=0;i<imgs.length;i++){
if(imgs[i].complete&&imgs[i].naturalWidth>0)ok++;}
document.getElementById('figures-loaded').textContent='figures loaded: '+ok+' of '+imgs.length;}
window.addEventListener('load',granshearCount);
</script>"""


def to_html(markdown, title):
    """A Markdown page as a standalone HTML page (headings, paragraphs, lists, tables, code,
    images; the figures by relative path).

    Parameters
    ----------
    markdown, title : str

    Returns
    -------
    str
    """
    out, lines, i = [], markdown.split("\n"), 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            out.append("<pre>%s</pre>" % html.escape("\n".join(lines[i + 1:j])))
            i = j + 1
            continue
        if line.startswith("|"):
            j = i
            while j < len(lines) and lines[j].startswith("|"):
                j += 1
            out.append(_table(lines[i:j]))
            i = j
            continue
        m = re.match(r"^(#{1,6})\s+(.*)", line)
        if m:
            n = len(m.group(1))
            out.append("<h%d>%s</h%d>" % (n, _inline(m.group(2)), n))
        elif _IMG.fullmatch(line.strip()):
            alt, src = _IMG.fullmatch(line.strip()).groups()
            out.append('<figure><img src="%s" alt="%s"><figcaption>%s</figcaption></figure>'
                       % (html.escape(src), html.escape(alt), html.escape(alt)))
        elif line.startswith("- "):
            j = i
            items = []
            while j < len(lines) and lines[j].startswith("- "):
                items.append("<li>%s</li>" % _inline(lines[j][2:]))
                j += 1
            out.append("<ul>%s</ul>" % "".join(items))
            i = j
            continue
        elif line.strip():
            j = i
            para = []
            while j < len(lines) and lines[j].strip() and not re.match(r"^(#|\||- |```|!\[)", lines[j]):
                para.append(lines[j])
                j += 1
            out.append("<p>%s</p>" % _inline(" ".join(para)))
            i = max(j, i + 1)
            continue
        i += 1
    return ("<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>%s</title><style>%s</style></head>\n<body>\n"
            "<p id='figures-loaded'>figures loaded: not counted (scripts off)</p>\n%s\n%s\n</body></html>\n"
            % (html.escape(title), STYLE, "\n".join(out), SCRIPT))


def write_beside(md_path):
    """index.html beside a Markdown page, its title the page's first heading.

    Parameters
    ----------
    md_path : str

    Returns
    -------
    str
        index.html's path.
    """
    with open(md_path) as f:
        text = f.read()
    first = next((l.lstrip("# ").strip() for l in text.splitlines() if l.startswith("#")), "granshear report")
    path = os.path.join(os.path.dirname(md_path), "index.html")
    write_atomic(path, to_html(text, first))
    return path


def figures(html_path):
    """The image sources an HTML page names.

    Parameters
    ----------
    html_path : str

    Returns
    -------
    list of str
    """
    with open(html_path) as f:
        return re.findall(r'<img src="([^"]+)"', f.read())


def missing_figures(html_path):
    """The figures an HTML page names that are not files beside it.

    Parameters
    ----------
    html_path : str

    Returns
    -------
    list of str
    """
    base = os.path.dirname(html_path)
    return [s for s in figures(html_path) if not os.path.isfile(os.path.join(base, html.unescape(s)))]
