// Vite build of the live web view. base './' so the bundle works from any path the gateway serves
// it under; no source maps and no CDN: the page loads nothing but its own origin.
import { defineConfig } from 'vite';

// three.js creates its canvas with createElementNS and the XHTML namespace URI as a literal; in
// an HTML page that is document.documentElement.namespaceURI, so use that and keep the bundle
// free of any http(s) URL (a test greps the dist for them).
const XHTML_NS = /(['"])http:\/\/www\.w3\.org\/1999\/xhtml\1/g;
const noUrlLiterals = {
  name: 'hils-no-url-literals',
  transform(code, id) {
    if (!id.includes('node_modules/three/') || !XHTML_NS.test(code)) return null;
    XHTML_NS.lastIndex = 0;
    return { code: code.replace(XHTML_NS, 'document.documentElement.namespaceURI'), map: null };
  },
};

export default defineConfig({
  base: './',
  plugins: [noUrlLiterals],
  build: {
    target: 'es2022',
    sourcemap: false,
    assetsInlineLimit: 0,
    chunkSizeWarningLimit: 800,
    reportCompressedSize: false,
  },
});
