/* Leptonica, opened when the first picture is measured (lept.c), so that no other command
 * loads it and the image libraries it links (TIFF, WebP, OpenJPEG, GIF, ...: 17 of them,
 * which doubled every command's start). The measurement's sources include this header
 * instead of <allheaders.h>: each function they call is the loaded library's, through the
 * table below, under its own name. */
#ifndef BC_MEASURE_LEPT_H
#define BC_MEASURE_LEPT_H

#include <allheaders.h>

#define BC_LEPT_FUNCTIONS(X)                                                                      \
    X(boxaDestroy) X(boxaGetCount) X(leptSetStderrHandler) X(pixClearAll) X(pixClone)             \
    X(pixCloseSafeBrick) X(pixConnComp) X(pixConvertTo8) X(pixCountPixels) X(pixCreate)           \
    X(pixDestroy) X(pixErodeBrick) X(pixGetData) X(pixGetHeight) X(pixGetPixel) X(pixGetWidth)    \
    X(pixGetWpl) X(pixHolesByFilling) X(pixInvert) X(pixOpenBrick) X(pixOr)                       \
    X(pixOtsuAdaptiveThreshold) X(pixRasterop) X(pixRead) X(pixReadMem) X(pixThinConnected)       \
    X(pixaDestroy) X(pixaGetBoxGeometry) X(pixaGetPix) X(setMsgSeverity)

typedef struct bc_lept_api {
#define BC_LEPT_SLOT(f) __typeof__(f) *p_##f;
    BC_LEPT_FUNCTIONS(BC_LEPT_SLOT)
#undef BC_LEPT_SLOT
} bc_lept_api;

extern bc_lept_api bc_lept;

/* Open the library once (thread-safe), quieted (it prints nothing); BC_OK, or BC_ERR_IO
 * saying which package to install. */
int bc_lept_load(void);

#define boxaDestroy (*bc_lept.p_boxaDestroy)
#define boxaGetCount (*bc_lept.p_boxaGetCount)
#define leptSetStderrHandler (*bc_lept.p_leptSetStderrHandler)
#define pixClearAll (*bc_lept.p_pixClearAll)
#define pixClone (*bc_lept.p_pixClone)
#define pixCloseSafeBrick (*bc_lept.p_pixCloseSafeBrick)
#define pixConnComp (*bc_lept.p_pixConnComp)
#define pixConvertTo8 (*bc_lept.p_pixConvertTo8)
#define pixCountPixels (*bc_lept.p_pixCountPixels)
#define pixCreate (*bc_lept.p_pixCreate)
#define pixDestroy (*bc_lept.p_pixDestroy)
#define pixErodeBrick (*bc_lept.p_pixErodeBrick)
#define pixGetData (*bc_lept.p_pixGetData)
#define pixGetHeight (*bc_lept.p_pixGetHeight)
#define pixGetPixel (*bc_lept.p_pixGetPixel)
#define pixGetWidth (*bc_lept.p_pixGetWidth)
#define pixGetWpl (*bc_lept.p_pixGetWpl)
#define pixHolesByFilling (*bc_lept.p_pixHolesByFilling)
#define pixInvert (*bc_lept.p_pixInvert)
#define pixOpenBrick (*bc_lept.p_pixOpenBrick)
#define pixOr (*bc_lept.p_pixOr)
#define pixOtsuAdaptiveThreshold (*bc_lept.p_pixOtsuAdaptiveThreshold)
#define pixRasterop (*bc_lept.p_pixRasterop)
#define pixRead (*bc_lept.p_pixRead)
#define pixReadMem (*bc_lept.p_pixReadMem)
#define pixThinConnected (*bc_lept.p_pixThinConnected)
#define pixaDestroy (*bc_lept.p_pixaDestroy)
#define pixaGetBoxGeometry (*bc_lept.p_pixaGetBoxGeometry)
#define pixaGetPix (*bc_lept.p_pixaGetPix)
#define setMsgSeverity (*bc_lept.p_setMsgSeverity)

#endif
