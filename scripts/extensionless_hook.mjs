// A Node module-resolution hook for packages published for bundlers, whose ESM files import
// modules without their '.js' (quickhull3d: './QuickHull', 'gl-vec3/dot'): retries such an
// import with '.js'.
export async function resolve(specifier, context, next) {
  try {
    return await next(specifier, context);
  } catch (error) {
    const lastPart = specifier.split('/').at(-1);
    if (error?.code !== 'ERR_MODULE_NOT_FOUND' || lastPart.includes('.') || !specifier.includes('/')) throw error;
    return next(`${specifier}.js`, context);
  }
}
