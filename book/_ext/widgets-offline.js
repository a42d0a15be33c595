// Loaded after require.js and right before the widget manager (embed-amd.js); make book copies it next to them.
(function () {
  var here = document.currentScript.src.replace(/[^/]*$/, "");

  // 1. The manager's icon fonts sit next to it in the book's _static/html-manager/ folder, not on a CDN.
  window.__jupyter_widgets_assets_path__ = here;  // read by the manager's own bundle
  if (window.requirejs) {  // the bundled AMD modules (the controls' styles) find their assets from their module URI
    window.requirejs.config({paths: {"@jupyter-widgets/html-manager/dist": here.replace(/\/$/, "")}});
  }

  // 2. The widgets typeset their labels with MathJax 2's MathJax.Hub.Queue, which MathJax 3 (the book's) lacks:
  //    without this every labelled widget throws "Cannot read properties of undefined (reading 'Queue')".
  //    MathJax 3 replaces window.MathJax when it starts, so the shim is added to whatever becomes window.MathJax.
  function addHub(mathjax) {
    if (!mathjax || !mathjax.version || mathjax.Hub) return;
    mathjax.Hub = {
      Queue: function (job) {
        var element = job && job[2];
        var ready = (mathjax.startup && mathjax.startup.promise) || Promise.resolve();
        ready.then(function () {
          return mathjax.typesetPromise ? mathjax.typesetPromise(element ? [element] : undefined) : null;
        });
      }
    };
  }
  var current = window.MathJax;
  addHub(current);
  Object.defineProperty(window, "MathJax", {
    configurable: true,
    get: function () { return current; },
    set: function (value) { current = value; addHub(value); }
  });
})();
