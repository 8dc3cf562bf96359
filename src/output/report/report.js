/* The front page's table: sorting by a column and filtering by verdict and series. The table
 * is plain HTML without this script; this only reorders and hides its rows. */
(function () {
  "use strict";
  var table = document.getElementById("state-table");
  if (!table) return;
  var body = table.tBodies[0];
  var rows = Array.prototype.slice.call(body.rows);

  function value(row, col, numeric) {
    var cell = row.cells[col];
    if (!numeric) return cell.textContent;
    var v = cell.getAttribute("data-v");
    return v === null ? null : parseFloat(v);
  }

  /* Numbers ascending (or descending); a cell without a number (no such figure) sorts last
   * either way; ties keep the table's order. */
  function sortBy(th, col) {
    var numeric = th.getAttribute("data-sort") === "n";
    var asc = th.getAttribute("aria-sort") !== "ascending";
    var heads = table.tHead.rows[0].cells;
    for (var i = 0; i < heads.length; i++) heads[i].removeAttribute("aria-sort");
    th.setAttribute("aria-sort", asc ? "ascending" : "descending");
    var keyed = rows.map(function (r, i) { return [value(r, col, numeric), i, r]; });
    keyed.sort(function (a, b) {
      if (a[0] === null || b[0] === null) {
        if (a[0] === b[0]) return a[1] - b[1];
        return a[0] === null ? 1 : -1;
      }
      if (a[0] < b[0]) return asc ? -1 : 1;
      if (a[0] > b[0]) return asc ? 1 : -1;
      return a[1] - b[1];
    });
    keyed.forEach(function (k) { body.appendChild(k[2]); });
  }

  var heads = table.tHead.rows[0].cells;
  Array.prototype.forEach.call(heads, function (th, col) {
    th.addEventListener("click", function () { sortBy(th, col); });
    if (th.hasAttribute("data-sort")) th.tabIndex = 0;
    th.addEventListener("keydown", function (e) { if (e.key === "Enter") sortBy(th, col); });
  });

  function distinct(attr) {
    var seen = [];
    rows.forEach(function (r) {
      var v = r.getAttribute(attr);
      if (seen.indexOf(v) < 0) seen.push(v);
    });
    return seen;
  }

  function makeSelect(label, attr) {
    var l = document.createElement("label");
    l.textContent = label + " ";
    var s = document.createElement("select");
    s.id = "filter-" + attr.replace("data-", "");
    var all = document.createElement("option");
    all.value = "";
    all.textContent = "all";
    s.appendChild(all);
    distinct(attr).forEach(function (v) {
      var o = document.createElement("option");
      o.value = v;
      o.textContent = v;
      s.appendChild(o);
    });
    l.appendChild(s);
    return l;
  }

  var filters = document.getElementById("filters");
  var fv = makeSelect("verdict", "data-verdict"), fs = makeSelect("series", "data-series");
  filters.appendChild(fv);
  filters.appendChild(fs);
  var count = document.createElement("span");
  filters.appendChild(count);

  function apply() {
    var v = fv.querySelector("select").value, s = fs.querySelector("select").value, n = 0;
    rows.forEach(function (r) {
      var show = (!v || r.getAttribute("data-verdict") === v) &&
                 (!s || r.getAttribute("data-series") === s);
      r.hidden = !show;
      n += show ? 1 : 0;
    });
    count.textContent = n + " of " + rows.length + " states";
  }
  fv.addEventListener("change", apply);
  fs.addEventListener("change", apply);
  apply();
})();
