/* test_truck.c — parameters, validation, families, static loads and axle
 * distances (vrsh-model(7), THE PAPER'S TRUCK), each computed here independently. */
#include "ctest.h"
#include "truck.h"
#include <string.h>

TEST(defaults_match_model_table)
{
    Truck t;
    truck_default(&t);
    NEAR(t.M1, 4871, 0, 0); NEAR(t.M2, 27542, 0, 0);
    NEAR(t.KT1, 8.9665e5, 0, 0); NEAR(t.KT5, 1.7933e6, 0, 0);
    NEAR(t.C3, 3.3098e4, 0, 0); NEAR(t.mu1, 0.05, 0, 0); NEAR(t.mu3, 0.06, 0, 0);
    NEAR(t.l10, 3.121, 0, 0); NEAR(t.Isy, 4e5, 0, 0); NEAR(t.I3x, 750, 0, 0);
    NEAR(t.Kbs1, 10 * t.K1, 1e-15, 0); NEAR(t.Kbs2, 10 * t.K2, 1e-15, 0);
    NEAR(t.Kbs3, 10 * t.K3, 1e-15, 0);
    NEAR(t.vmu, 0.01, 0, 0); NEAR(t.g, 9.81, 0, 0); NEAR(t.bk, 0.5, 0, 0);
    NEAR(truck_l5(&t), 4.822, 0, 1e-12);
    CHECK(truck_nparams == 56, "%d parameters", truck_nparams);
    for (int i = 0; i < truck_nparams; i++)
        for (int j = i + 1; j < truck_nparams; j++)
            CHECK(strcmp(truck_params[i].name, truck_params[j].name) != 0, "duplicate %s", truck_params[i].name);
    CHECK(truck_param_index("l5") < 0, "l5 must not be a settable parameter");
    CHECK(truck_param_index("KT3") >= 0 && truck_param_index("kt3") < 0, "lookup is exact");
}

TEST(static_axle_loads)
{
    Truck t; TruckStatic s; char err[200];
    truck_default(&t);
    CHECK(truck_static(&t, &s, err, sizeof err) == 0, "%s", err);
    /* independent: moments about the kingpin and the tractor axles */
    double g = 9.81, Ws = 27542 * g, Wc = 4871 * g;
    double Pk = Ws * 4.862 / (5.057 + 4.862);
    double S3 = Ws - Pk;
    double S2 = (Wc * 0.847 + Pk * (0.847 + 3.121)) / (0.847 + 3.356);
    double S1 = Wc + Pk - S2;
    NEAR(s.Pk, Pk, 1e-12, 0); NEAR(s.S[2], S3, 1e-12, 0);
    NEAR(s.S[1], S2, 1e-12, 0); NEAR(s.S[0], S1, 1e-12, 0);
    const double tonnes[5] = { 5.23, 7.64, 7.64, 7.68, 7.68 };
    for (int a = 0; a < 5; a++) NEAR(2 * s.FS[a] / g / 1000, tonnes[a], 1e-3, 0);
    NEAR(s.total, (4871 + 27542 + 584 + 1554 + 1314) * g, 1e-12, 0);
    NEAR(s.total / g / 1000, 35.87, 1e-3, 0);
    /* walking beam split by lever arms */
    t.l3 = 0.5; t.l4 = 1.0;
    truck_static(&t, &s, err, sizeof err);
    NEAR(s.FS[1] / s.FS[2], 2.0, 1e-12, 0);
}

TEST(axle_distances)
{
    Truck t; double d[5];
    truck_default(&t);
    truck_distances(&t, d);
    const double want[5] = { 0, 3.542, 4.864, 13.226, 14.548 };
    for (int a = 0; a < 5; a++) NEAR(d[a], want[a], 0, 1e-9);
}

TEST(validation)
{
    Truck t; char err[200];
    int iM1 = truck_param_index("M1"), iC1 = truck_param_index("C1"), ifd = truck_param_index("fd2");
    CHECK(truck_check_value(iM1, -1, err, sizeof err) != 0 && strstr(err, "> 0 kg"), "%s", err);
    CHECK(truck_check_value(iM1, 0, err, sizeof err) != 0, "mass 0 accepted");
    CHECK(truck_check_value(iM1, NAN, err, sizeof err) != 0 && strstr(err, "finite"), "%s", err);
    CHECK(truck_check_value(iC1, 0, err, sizeof err) == 0, "damping 0 refused: %s", err);
    CHECK(truck_check_value(iC1, -1, err, sizeof err) != 0 && strstr(err, ">= 0"), "%s", err);
    CHECK(truck_check_value(ifd, 0, err, sizeof err) == 0, "clearance 0 refused");
    CHECK(truck_check_value(truck_param_index("vmu"), 0, err, sizeof err) != 0, "vmu 0 accepted");
    truck_default(&t);
    CHECK(truck_validate(&t, err, sizeof err) == 0, "defaults invalid: %s", err);
    t.Isx = -3;
    CHECK(truck_validate(&t, err, sizeof err) != 0 && strstr(err, "'Isx'"), "%s", err);
    /* kingpin far behind the drive axle: the front suspension would pull */
    truck_default(&t);
    t.l10 = 20;
    CHECK(truck_validate(&t, err, sizeof err) != 0 && strstr(err, "S1") && strstr(err, "impossible"),
          "%s", err);
    truck_default(&t);
    t.l3 = 0.001; t.l4 = 0.001;   /* tiny but positive: still possible */
    CHECK(truck_validate(&t, err, sizeof err) == 0, "%s", err);
}

TEST(family_multipliers)
{
    Truck t, d;
    truck_default(&t); truck_default(&d);
    CHECK(truck_scale(&t, "KT", 1.5) == 0, "KT family");
    NEAR(t.KT1, 1.5 * d.KT1, 1e-15, 0); NEAR(t.KT4, 1.5 * d.KT4, 1e-15, 0);
    NEAR(t.CT1, d.CT1, 0, 0);
    CHECK(truck_scale(&t, "K", 2) == 0, "K family");
    NEAR(t.K2, 2 * d.K2, 1e-15, 0); NEAR(t.Kbs2, d.Kbs2, 0, 0); NEAR(t.KT2, 1.5 * d.KT2, 1e-15, 0);
    truck_scale(&t, "m", 2);
    NEAR(t.mA2, 2 * d.mA2, 1e-15, 0); NEAR(t.I3y, 2 * d.I3y, 1e-15, 0); NEAR(t.M1, d.M1, 0, 0);
    truck_scale(&t, "M", 0.5);
    NEAR(t.M2, 0.5 * d.M2, 1e-15, 0); NEAR(t.Isx, 0.5 * d.Isx, 1e-15, 0); NEAR(t.mA1, 2 * d.mA1, 1e-15, 0);
    truck_scale(&t, "CT2", 3);
    NEAR(t.CT2, 3 * d.CT2, 1e-15, 0); NEAR(t.CT3, d.CT3, 0, 0);
    CHECK(truck_scale(&t, "KX", 2) != 0, "unknown family accepted");
}

TEST(did_you_mean)
{
    char buf[200];
    int n = names_closest("KT6", truck_params, sizeof(TruckParam), truck_nparams, 3, buf, sizeof buf);
    CHECK(n == 3 && strncmp(buf, "KT1, KT2, KT3", 13) == 0, "got %d '%s'", n, buf);
    n = names_closest("kt2", truck_params, sizeof(TruckParam), truck_nparams, 3, buf, sizeof buf);
    CHECK(n >= 1 && strncmp(buf, "KT2", 3) == 0, "got '%s'", buf);
    static const char *const opts[] = { "speed", "warmup", "duration" };
    n = names_closest("sped", opts, sizeof opts[0], 3, 3, buf, sizeof buf);
    CHECK(n == 1 && strcmp(buf, "speed") == 0, "got '%s'", buf);
    n = names_closest("zzzzzzzz", opts, sizeof opts[0], 3, 3, buf, sizeof buf);
    CHECK(n == 0 && buf[0] == '\0', "got '%s'", buf);
}

int main(void)
{
    RUN(defaults_match_model_table);
    RUN(static_axle_loads);
    RUN(axle_distances);
    RUN(validation);
    RUN(family_multipliers);
    RUN(did_you_mean);
    return ctest_failed != 0;
}
