// MathJax 4 configuration for pymdownx.arithmatex (generic mode): only the elements it marks
// with class "arithmatex" are typeset. MathJax itself (tex-svg.js, vendored beside this file in
// mathjax/, see mathjax/SOURCE.txt) and every file it loads are served from this site.
window.MathJax = {
  loader: {
    // The fonts' default path is a CDN: the font files MathJax loads on demand (the
    // characters beyond the basic ones) are served from the site, beside tex-svg.js.
    paths: { fonts: "[mathjax]/fonts" }
  },
  tex: {
    inlineMath: [["\\(", "\\)"]],
    displayMath: [["\\[", "\\]"]],
    processEscapes: true,
    processEnvironments: true,
    tags: "ams"
  },
  options: {
    ignoreHtmlClass: ".*|",
    processHtmlClass: "arithmatex",
    // The semantic enrichment (for speech) runs in a web worker, which a page opened from disk
    // (file://) may not start: typesetting then never finishes.
    menuOptions: { settings: { enrich: false } }
  },
  output: {
    // On screen a display formula wider than the column is broken into lines at its operators,
    // as a typesetter would, instead of scrolling sideways (a phone's column is about 20 em):
    // the site's pages carry the formulas the narration broke by hand as one line for this
    // (mdof.report.screen). The print page (make pdf) keeps the rows broken by hand for the A4
    // column; there MathJax breaks nothing, as the screen it is loaded on is not the sheet.
    displayOverflow: document.querySelector(".print-page") ? "overflow" : "linebreak"
  },
  svg: {
    fontCache: "global"
  },
  startup: {
    pageReady: function () {
      return MathJax.startup.defaultPageReady().then(fitWideFormulas);
    }
  }
};

// What MathJax cannot break stays wider than a phone's column: a matrix of the equations of
// motion (its rows and columns are one piece). Such a formula a little wider than the column
// (up to 15 %: tests/test_legibility.py holds a formula at 85 % of the text at least) is set a
// little smaller to fit, so that its equation number is on screen;
// a wider one keeps the text's size and scrolls. Not on the print page, whose rows fit the sheet.
function fitWideFormulas() {
  if (document.querySelector(".print-page")) return;
  document.querySelectorAll("div.arithmatex > mjx-container[display]").forEach(function (box) {
    var svg = box.querySelector("svg");
    if (!svg) return;
    box.style.fontSize = "";
    // The formula's block may reach into the page's margins (Material's below 45em): its room
    // is the block's content, the text column.
    var block = getComputedStyle(box.parentNode);
    var room = box.parentNode.clientWidth - parseFloat(block.paddingLeft) - parseFloat(block.paddingRight);
    var wide = svg.getBoundingClientRect().width;
    if (wide > room + 0.5 && room / wide >= 0.85) {
      var size = parseFloat(getComputedStyle(box).fontSize);
      box.style.fontSize = (Math.floor(size * room / wide * 10) / 10) + "px";
    }
  });
}

// With Material's instant navigation the page body is replaced without a reload: typeset again.
if (typeof document$ !== "undefined") {
  document$.subscribe(function () {
    if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
      MathJax.startup.promise = MathJax.startup.promise.then(function () {
        MathJax.typesetClear();
        MathJax.texReset();
        return MathJax.typesetPromise();
      }).then(fitWideFormulas);
    }
  });
}
