/* uk_geo_check — what a tank .geo may do, checked before gmsh reads it.
 *
 * gmsh's .geo language can start processes (System, SystemCall,
 * NonBlockingSystemCall, OnelabRun), end the program (Exit, Abort), wait
 * (Sleep) and write files (Print, Save, CreateDir, Printf(...) > "file").  A
 * tank .geo describes geometry only: those statements are refused with
 * "file:line", in the file and in every file it Includes or Merges as .geo
 * (docs/geometries.md, "What a .geo may do"). */
#ifndef UK_GEO_CHECK_H
#define UK_GEO_CHECK_H

/* UK_OK when `path` and the .geo files it pulls in use no refused statement;
 * UK_ERR_INPUT naming file:line and the statement otherwise, UK_ERR_IO when
 * one of them cannot be read. */
int uk_geo_check(const char *path);

#endif
