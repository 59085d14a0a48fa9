// The Web Worker's loader (every worker the app starts, and the one index.html starts with the
// page): wasm-bindgen's glue, then the module (or its URL) from the page's message
// `{ module_or_path }`. Requests that come before the wasm listens are kept and handed to it once
// it does, so the page sends its first run without waiting for `ready`.
importScripts('./worker.js');
var early = [];
self.onmessage = function (m) {
  if (!(m.data && typeof m.data === 'object' && 'module_or_path' in m.data)) { early.push(m); return; }
  self.onmessage = function (m) { early.push(m); };
  wasm_bindgen({ module_or_path: m.data.module_or_path }).then(function () {
    var q = early; early = [];
    for (var i = 0; i < q.length; i++) self.onmessage(q[i]);
  }, function (e) {
    postMessage(JSON.stringify({ kind: 'panic', message: 'the worker could not start: ' + e }));
  });
};
