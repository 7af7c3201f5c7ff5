// How the tests and the load-time benchmark start Debian's Chromium: headless, nothing of its own
// on the network, and software WebGL (SwiftShader through ANGLE) since there is no GPU; Chromium
// only falls back to SwiftShader when told that it may (--enable-unsafe-swiftshader).
export const CHROMIUM_ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
];
