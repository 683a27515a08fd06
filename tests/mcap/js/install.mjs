// Installs the packages pinned by package-lock.json into a folder with `npm ci`, for the checks
// of this folder. Without npm or the registry the check fails: it never passes on a reader it did
// not run.
import { spawnSync } from "node:child_process";
import { copyFileSync, mkdirSync, realpathSync } from "node:fs";
import { createRequire } from "node:module";
import path from "node:path";
import { fileURLToPath } from "node:url";

export function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exit(1);
}

// Returns a require() that resolves from installDir's node_modules.
export function installPinned(installDir) {
  const here = path.dirname(fileURLToPath(import.meta.url));
  mkdirSync(installDir, { recursive: true });
  if (realpathSync(here) !== realpathSync(installDir)) {
    for (const file of ["package.json", "package-lock.json"]) copyFileSync(path.join(here, file), path.join(installDir, file));
  }
  const npmArgs = ["ci", "--prefix", installDir, "--no-audit", "--no-fund", "--ignore-scripts"];
  npmArgs.push("--fetch-retries=1", "--fetch-timeout=60000");
  const npm = spawnSync("npm", npmArgs, { stdio: ["ignore", "inherit", "inherit"] });
  if (npm.error) fail(`cannot run npm (${npm.error.code}): install it (Debian: apt-get install npm)`);
  if (npm.status !== 0) {
    fail(`npm ci exited with ${npm.status}: the packages pinned by package-lock.json could not be installed` +
      " (is the npm registry reachable?)");
  }
  return createRequire(path.join(installDir, "package.json"));
}
