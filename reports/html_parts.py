"""Pieces of the self-contained HTML pages the report scripts write (make_report.py,
stability_report.py, sweep_report.py): tables, embedded figures, table cells, and
the page itself, written atomically (a temporary file renamed into place)."""
import base64
import html
import os


def table(header, rows):
    out = ["<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>"]
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>")
    return "\n".join(out + ["</table>"])


def embed(png, alt):
    """An <img> holding the PNG itself (base64), so the page needs no other file."""
    data = base64.b64encode(png.read_bytes()).decode()
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{data}" style="max-width:100%">'


def cell(v, spec="g"):
    """A table cell's text: numbers formatted with spec, None empty, the rest escaped."""
    if v is None:
        return ""
    return html.escape(format(v, spec) if isinstance(v, (int, float)) else str(v))


def write_page(path, title, body, cell_font="90%", extra_css=""):
    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>" + html.escape(title) + "</title><style>"
            "body{font-family:sans-serif;max-width:1100px;margin:auto} table{border-collapse:collapse;margin:1em 0}"
            f"td,th{{border:1px solid #999;padding:3px 6px;font-size:{cell_font}}}" + extra_css +
            "</style></head><body>" + body + "</body></html>\n")
    tmp = path.parent / f".{path.name}.tmp"
    tmp.write_text(page)
    os.replace(tmp, path)
