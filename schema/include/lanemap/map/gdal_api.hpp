#pragma once
// GDAL, loaded when a command first needs it (a GeoPackage, a vector file), not when lanemap starts.
//
// Linked directly, GDAL and the hundred libraries it pulls in cost every run of every command about
// 0.1 s in the dynamic loader (an empty program linked to GDAL starts in 90 ms, one linked to
// SpatiaLite in 30 ms), though most commands never call it. Here it is opened with dlopen on the first
// call of gdal::api() and its C functions are called through a table of pointers typed from GDAL's own
// declarations (a signature that differs fails to compile, not to run).
//
// Call sites write gdal::GDALOpenEx(...) for GDALOpenEx(...): same name, same arguments.
#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

#include <utility>

namespace lanemap::gdal {

// Every GDAL function lanemap calls; add one here to call it.
#define LANEMAP_GDAL_FUNCTIONS(X)                                                                                                   \
    X(CPLGetLastErrorMsg) X(CPLQuietErrorHandler) X(CPLSetErrorHandler) X(CSLDestroy) X(CSLSetNameValue) X(GDALAllRegister)         \
    X(GDALClose) X(GDALCreate) X(GDALDatasetCommitTransaction) X(GDALDatasetCreateLayer) X(GDALDatasetGetLayer)                     \
    X(GDALDatasetGetLayerByName) X(GDALDatasetGetLayerCount) X(GDALDatasetStartTransaction) X(GDALGetDriverByName) X(GDALOpenEx)    \
    X(OCTDestroyCoordinateTransformation) X(OCTNewCoordinateTransformation) X(OGR_F_Create) X(OGR_F_Destroy) X(OGR_F_GetFID)         \
    X(OGR_F_GetFieldAsDouble) X(OGR_F_GetFieldAsInteger64) X(OGR_F_GetFieldAsString) X(OGR_F_GetFieldIndex) X(OGR_F_GetGeometryRef) \
    X(OGR_F_IsFieldSetAndNotNull) X(OGR_F_SetFID) X(OGR_F_SetFieldDouble) X(OGR_F_SetFieldInteger64) X(OGR_F_SetFieldString)         \
    X(OGR_F_SetGeometryDirectly) X(OGR_Fld_Create) X(OGR_Fld_Destroy) X(OGR_GT_Flatten) X(OGR_G_AddGeometryDirectly)                 \
    X(OGR_G_AddPoint_2D) X(OGR_G_Clone) X(OGR_G_CreateGeometry) X(OGR_G_DestroyGeometry) X(OGR_G_GetGeometryCount)                   \
    X(OGR_G_GetGeometryRef) X(OGR_G_GetGeometryType) X(OGR_G_GetPointCount) X(OGR_G_GetX) X(OGR_G_GetY) X(OGR_G_SetPoint_2D)         \
    X(OGR_G_Transform) X(OGR_L_CreateFeature) X(OGR_L_CreateField) X(OGR_L_GetLayerDefn) X(OGR_L_GetNextFeature)                     \
    X(OGR_L_GetSpatialRef) X(OGR_L_ResetReading) X(OSRClone) X(OSRDestroySpatialReference) X(OSRImportFromEPSG) X(OSRIsSame)         \
    X(OSRNewSpatialReference) X(OSRSetAxisMappingStrategy)

/// GDAL's functions, resolved from the library lanemap was built against.
struct Api {
#define LANEMAP_GDAL_POINTER(f) decltype(&::f) f = nullptr;
    LANEMAP_GDAL_FUNCTIONS(LANEMAP_GDAL_POINTER)
#undef LANEMAP_GDAL_POINTER
};

/// The table, GDAL loaded on the first call (thread-safe). Throws lanemap::Error naming the library and
/// the loader's message where it cannot be loaded or lacks a function.
const Api& api();

// gdal::F(args...) calls GDAL's F.
#define LANEMAP_GDAL_FORWARD(f)                                                                                                     \
    template <typename... A>                                                                                                        \
    inline decltype(auto) f(A&&... a) {                                                                                             \
        return api().f(std::forward<A>(a)...);                                                                                      \
    }
LANEMAP_GDAL_FUNCTIONS(LANEMAP_GDAL_FORWARD)
#undef LANEMAP_GDAL_FORWARD

/// wkbFlatten (a macro of GDAL's that calls OGR_GT_Flatten).
inline OGRwkbGeometryType flatten(OGRwkbGeometryType t) { return api().OGR_GT_Flatten(t); }

} // namespace lanemap::gdal
